// How the haptic loop runs. Checked by validate() (and so by the HapticLoop
// constructor): a bad field is a std::invalid_argument naming it and its range.
#pragma once

#include <atomic>
#include <cstdint>

namespace vfix {

// Each option is tried on the haptic thread when requested; refusal is a note
// in the report, never an error (a laptop without CAP_SYS_NICE still runs).
struct RealtimeOptions {
  bool fifo = false;       // SCHED_FIFO for the haptic thread
  int fifo_priority = 80;  // 1..99
  bool lock_memory = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) for the run
  int cpu = -1;              // pin the haptic thread to this CPU; -1 = any
  // (Always, whatever these say: timer slack 1 ns, see realtime.cpp.)
};

struct LoopConfig {
  static constexpr double kMinRateHz = 100;
  static constexpr double kMaxRateHz = 20'000;
  static constexpr double kMaxSpinS = 0.01;

  double rate_hz = 1000;   // Hz, 100..20000
  bool free_run = false;   // back-to-back ticks, no sleep: measures the highest sustainable rate
  // Back-to-back ticks whose time advances by exactly one period each: a
  // simulation as fast as the machine runs it (simulated devices, which
  // take their time from the tick; deadlines are not counted).
  bool sim_time = false;
  double seconds = 0;      // s, run length; 0 = until max_ticks or request_stop
  uint64_t max_ticks = 0;  // 0 = no limit
  double spin_s = 50e-6;   // s, 0..0.01: busy-wait this long before each deadline
  RealtimeOptions rt;
  // The guardian's heartbeat (guard/guard_client.hpp), or null for none:
  // after each tick's writes the haptic thread stores CLOCK_MONOTONIC ns
  // there, and 0 once the loop has sent its final commands (nothing to
  // guard: the devices are safe).
  std::atomic<int64_t>* heartbeat_ns = nullptr;
};

// [any] Throws vfix::InputError (a std::invalid_argument, core/check.hpp):
// "LoopConfig.<field> must be ..., got <value>".
void validate(const LoopConfig& config);

}  // namespace vfix
