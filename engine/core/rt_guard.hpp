// The real-time rules, checked: count the allocations, locks and throws a
// thread makes while armed. The counting itself lives in the vfix_rtguard
// interposer, which only an executable can carry (it replaces malloc); this
// header finds it at run time. Without it, available() is false and every
// count stays zero, so callers report "allocation counting unavailable"
// instead of a false zero.
//
// Every function here is [thread-safe, real-time safe]: after the one-time
// lookup (done when libvfix is loaded) each is an indirect call and a TLS
// access. Counts are per thread and arming nests.
#pragma once

#include <cstdint>

namespace vfix::rt {

struct Counts {
  uint64_t allocations = 0;
  uint64_t frees = 0;
  uint64_t locks = 0;
  uint64_t throws = 0;
};

inline Counts operator-(const Counts& a, const Counts& b) noexcept {
  return {a.allocations - b.allocations, a.frees - b.frees, a.locks - b.locks,
          a.throws - b.throws};
}
inline Counts& operator+=(Counts& a, const Counts& b) noexcept {
  a.allocations += b.allocations;
  a.frees += b.frees;
  a.locks += b.locks;
  a.throws += b.throws;
  return a;
}
// Any violation at all.
inline bool any(const Counts& c) noexcept {
  return c.allocations + c.frees + c.locks + c.throws > 0;
}
inline bool operator==(const Counts& a, const Counts& b) noexcept {
  return a.allocations == b.allocations && a.frees == b.frees && a.locks == b.locks &&
         a.throws == b.throws;
}

// What this process can count. Under ASan/TSan builds only allocations.
struct Features {
  bool allocations = false;
  bool locks = false;
  bool throws = false;
};

// True when the interposer is in this process and counts allocations.
bool available() noexcept;
Features features() noexcept;

void arm() noexcept;
void disarm() noexcept;
// Zeroes the calling thread's counts.
void reset() noexcept;
// The calling thread's counts since its last reset().
Counts counts() noexcept;

// Arms for a scope.
class ScopedArm {
 public:
  ScopedArm() noexcept { arm(); }
  ~ScopedArm() { disarm(); }
  ScopedArm(const ScopedArm&) = delete;
  ScopedArm& operator=(const ScopedArm&) = delete;
};

}  // namespace vfix::rt
