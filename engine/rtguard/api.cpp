// The exported C interface; see rtguard.h.
#include "rtguard/rtguard.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "rtguard/thread_state.hpp"

namespace vfix::rtguard {

constinit thread_local ThreadState tls __attribute__((tls_model("initial-exec"))) = {};

[[noreturn]] void fatal(const char* what) noexcept {
  static const char prefix[] = "vfix_rtguard: fatal: ";
  // write(2), not stdio: stdio may allocate, and we may be inside malloc.
  [[maybe_unused]] ssize_t r = ::write(2, prefix, sizeof prefix - 1);
  r = ::write(2, what, std::strlen(what));
  r = ::write(2, "\n", 1);
  std::abort();
}

// Defined by whichever backend this build uses.
uint32_t backend_features() noexcept;

}  // namespace vfix::rtguard

using vfix::rtguard::tls;

extern "C" {

uint32_t vfix_rtguard_features(void) { return vfix::rtguard::backend_features(); }

void vfix_rtguard_arm(void) { ++tls.depth; }

void vfix_rtguard_disarm(void) {
  if (tls.depth != 0) --tls.depth;
}

void vfix_rtguard_reset(void) {
  tls.allocations = 0;
  tls.frees = 0;
  tls.locks = 0;
  tls.throws = 0;
}

void vfix_rtguard_counts(vfix_rtguard_counts_t* out) {
  if (out == nullptr) return;
  out->allocations = tls.allocations;
  out->frees = tls.frees;
  out->locks = tls.locks;
  out->throws = tls.throws;
}

}  // extern "C"
