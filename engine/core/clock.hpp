// The engine's time base: CLOCK_MONOTONIC, never adjusted by NTP or the
// user, so deadlines and latencies stay meaningful across wall-clock steps.
#pragma once

#include <cstdint>

namespace vfix {

// [thread-safe, real-time safe] Nanoseconds since an arbitrary fixed origin
// (boot). A vDSO read: no system call, no allocation.
int64_t monotonic_ns() noexcept;

// [thread-safe, real-time safe] The same clock in seconds.
double monotonic_s() noexcept;

}  // namespace vfix
