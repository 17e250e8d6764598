// What this build of the interposer can count.
#include <cstdint>

#include "rtguard/rtguard.h"

namespace vfix::rtguard {

#ifdef VFIX_RTGUARD_HOOKS
bool hooks_installed() noexcept;  // sanitizer_hooks.cpp
uint32_t backend_features() noexcept {
  // Under ASan/TSan only allocations are visible: their runtimes own malloc
  // and intercept the lock and throw entry points we would replace.
  return hooks_installed() ? VFIX_RTGUARD_ALLOCATIONS : 0u;
}
#else
uint32_t backend_features() noexcept {
  return VFIX_RTGUARD_ALLOCATIONS | VFIX_RTGUARD_LOCKS | VFIX_RTGUARD_THROWS;
}
#endif

}  // namespace vfix::rtguard
