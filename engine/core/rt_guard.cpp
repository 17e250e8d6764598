#include "core/rt_guard.hpp"

#include <dlfcn.h>

#include <cstring>

#include "rtguard/rtguard.h"

namespace vfix::rt {
namespace {

struct Api {
  uint32_t (*features)() = nullptr;
  void (*arm)() = nullptr;
  void (*disarm)() = nullptr;
  void (*reset)() = nullptr;
  void (*counts)(vfix_rtguard_counts_t*) = nullptr;
};

template <class Fn>
bool find(Fn& fn, const char* name) {
  void* sym = ::dlsym(RTLD_DEFAULT, name);
  if (sym == nullptr) return false;
  std::memcpy(&fn, &sym, sizeof fn);  // POSIX: function pointers fit in void*
  return true;
}

Api lookup() {
  Api a;
  // All or nothing: a partial set would mean a mismatched interposer.
  if (find(a.features, "vfix_rtguard_features") && find(a.arm, "vfix_rtguard_arm") &&
      find(a.disarm, "vfix_rtguard_disarm") && find(a.reset, "vfix_rtguard_reset") &&
      find(a.counts, "vfix_rtguard_counts"))
    return a;
  return Api{};
}

// Looked up while libvfix is being loaded, so that no real-time thread ever
// runs the lookup (dlsym may allocate) or waits on a static-init guard.
const Api api = lookup();

}  // namespace

bool available() noexcept { return features().allocations; }

Features features() noexcept {
  if (api.features == nullptr) return {};
  const uint32_t f = api.features();
  return {(f & VFIX_RTGUARD_ALLOCATIONS) != 0, (f & VFIX_RTGUARD_LOCKS) != 0,
          (f & VFIX_RTGUARD_THROWS) != 0};
}

void arm() noexcept {
  if (api.arm != nullptr) api.arm();
}

void disarm() noexcept {
  if (api.disarm != nullptr) api.disarm();
}

void reset() noexcept {
  if (api.reset != nullptr) api.reset();
}

Counts counts() noexcept {
  if (api.counts == nullptr) return {};
  vfix_rtguard_counts_t c{};
  api.counts(&c);
  return {c.allocations, c.frees, c.locks, c.throws};
}

}  // namespace vfix::rt
