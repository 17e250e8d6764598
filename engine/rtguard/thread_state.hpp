// The interposer's per-thread state. Initial-exec TLS: in an executable it is
// a fixed offset from the thread pointer, so reading it is one instruction and
// can never call __tls_get_addr (which may allocate) from inside malloc.
#pragma once

#include <cstdint>

namespace vfix::rtguard {

struct ThreadState {
  uint32_t depth;  // arming depth; counting happens while > 0
  uint64_t allocations;
  uint64_t frees;
  uint64_t locks;
  uint64_t throws;
};

// constinit: zero-initialised, no dynamic initialiser, so no TLS wrapper
// call on access and no state that malloc could see half-built.
extern constinit thread_local ThreadState tls __attribute__((tls_model("initial-exec")));

inline void count_allocation() noexcept {
  if (tls.depth != 0) [[unlikely]] ++tls.allocations;
}
inline void count_free() noexcept {
  if (tls.depth != 0) [[unlikely]] ++tls.frees;
}
inline void count_lock() noexcept {
  if (tls.depth != 0) [[unlikely]] ++tls.locks;
}
inline void count_throw() noexcept {
  if (tls.depth != 0) [[unlikely]] ++tls.throws;
}

// [any] Aborts with a message on stderr, without allocating: for a missing
// forwarding target, where continuing would recurse or lose the call.
[[noreturn]] void fatal(const char* what) noexcept;

}  // namespace vfix::rtguard
