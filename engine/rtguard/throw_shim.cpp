// __cxa_throw and __cxa_rethrow, replaced in the executable: every C++
// throw expression compiles to one of them, so counting here sees throws
// from any library or plugin. This file must contain no throw expression of
// its own: the compiler would then declare __cxa_throw with its own idea of
// the signature. Not built under sanitizers: ASan intercepts __cxa_throw.
#ifndef VFIX_RTGUARD_HOOKS

#include <atomic>

#include "rtguard/next_symbol.hpp"
#include "rtguard/thread_state.hpp"

using vfix::rtguard::count_throw;
using vfix::rtguard::next_symbol;

namespace {

using ThrowFn = void (*)(void*, void*, void (*)(void*));
using RethrowFn = void (*)();

std::atomic<ThrowFn> next_throw{nullptr};
std::atomic<RethrowFn> next_rethrow{nullptr};

__attribute__((constructor)) void resolve_throw_symbols() {
  next_symbol(next_throw, "__cxa_throw");
  next_symbol(next_rethrow, "__cxa_rethrow");
}

}  // namespace

extern "C" {

// The type_info* is passed through untouched, so void* is enough here.
[[noreturn]] void __cxa_throw(void* object, void* type, void (*destructor)(void*)) {
  count_throw();
  next_symbol(next_throw, "__cxa_throw")(object, type, destructor);
  __builtin_unreachable();
}

[[noreturn]] void __cxa_rethrow() {
  count_throw();
  next_symbol(next_rethrow, "__cxa_rethrow")();
  __builtin_unreachable();
}

}  // extern "C"

#endif  // VFIX_RTGUARD_HOOKS
