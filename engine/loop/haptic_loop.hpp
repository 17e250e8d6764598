// The fixed-rate haptic loop: one dedicated thread, absolute deadlines,
// per-phase latency accounting, no allocation once ticking.
//
// Scheduling. Tick k of the schedule (a "slot") is due at
// start + k / rate_hz. The thread sleeps with clock_nanosleep(TIMER_ABSTIME)
// to spin_s before the deadline, then spins to it, then runs read, evaluate,
// write, timing each.
//
// Overrun policy. A tick that ends after the next tick's deadline is a
// deadline miss. The loop then re-phases: the next tick runs at the first
// deadline still in the future, on the original grid, and the deadlines in
// between are skipped (counted), not run back to back. A burst of late ticks
// would feed a device stale, bunched commands and make the overrun worse;
// skipping keeps every tick that runs on time and keeps t on the grid.
//
// Free run: no sleep, ticks back to back; the report's achieved rate is the
// highest rate this handler sustains on this machine.
//
// Invariants. The haptic thread is marked (check::set_thread_latch), so a
// VFIX_DEMAND that fails on it records the failure instead of aborting. The
// loop looks at the latch after each phase: the rest of that tick is
// handler.fail_safe() (zero force, slaves hold), then the loop stops with
// StopReason::invariant and the report names the check (file:line,
// condition, message).
#pragma once

#include <atomic>

#include "loop/config.hpp"
#include "loop/report.hpp"
#include "loop/tick.hpp"

namespace vfix {

class HapticLoop {
 public:
  // [main-thread] Throws std::invalid_argument for a bad config (see validate()).
  explicit HapticLoop(LoopConfig config);
  HapticLoop(const HapticLoop&) = delete;
  HapticLoop& operator=(const HapticLoop&) = delete;

  // [main-thread] Runs `handler` on a new haptic thread until max_ticks,
  // `seconds` or request_stop(), whichever comes first, and returns what it
  // measured. Rethrows an exception from handler.on_start(). Throws
  // std::logic_error if this loop is already running.
  LoopReport run(TickHandler& handler);

  // [thread-safe] Ends run() after the current tick. Sticky: a stop requested
  // before run() makes run() return after zero ticks.
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return stop_.load(std::memory_order_relaxed); }

  const LoopConfig& config() const noexcept { return config_; }

  // [thread-safe] Deadline misses so far in the running (or last) run: the
  // live figure the terminal's status line shows (the report has the final).
  uint64_t misses_now() const noexcept { return misses_now_.load(std::memory_order_relaxed); }

 private:
  LoopConfig config_;
  std::atomic<uint64_t> misses_now_{0};  // written by the haptic thread only (a plain store)
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
};

}  // namespace vfix
