// Waiting for an absolute deadline on the haptic thread.
#pragma once

#include <cstdint>

namespace vfix {

// [haptic-thread, real-time safe] Sleeps (clock_nanosleep, TIMER_ABSTIME on
// CLOCK_MONOTONIC) until deadline_ns - spin_ns, then busy-waits until
// deadline_ns. Absolute, so a late wake-up never shifts later deadlines; the
// spin absorbs the kernel's wake-up latency. Returns at or after the deadline.
void wait_until(int64_t deadline_ns, int64_t spin_ns) noexcept;

}  // namespace vfix
