// Forwarding to the definition an interposed function hides.
#pragma once

#include <dlfcn.h>

#include <atomic>
#include <cstring>

#include "rtguard/thread_state.hpp"

namespace vfix::rtguard {

// The next definition of `name` after the executable (libc, libstdc++), found
// once. Normally resolved by a constructor before main(); the lazy path covers
// calls made by other libraries' constructors that run earlier. Resolving is
// idempotent, so two threads racing here store the same pointer.
template <class Fn>
Fn next_symbol(std::atomic<Fn>& cache, const char* name) noexcept {
  Fn fn = cache.load(std::memory_order_relaxed);
  if (fn != nullptr) [[likely]]
    return fn;
  void* sym = ::dlsym(RTLD_NEXT, name);
  if (sym == nullptr) fatal(name);
  // POSIX guarantees a function pointer round-trips through void*; memcpy
  // says so without a cast that -Wpedantic would question.
  std::memcpy(&fn, &sym, sizeof fn);
  cache.store(fn, std::memory_order_relaxed);
  return fn;
}

}  // namespace vfix::rtguard
