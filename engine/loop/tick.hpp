// What the haptic loop calls, once per tick, on its own thread.
#pragma once

#include <cstdint>

namespace vfix {

struct TickContext {
  uint64_t index = 0;  // ticks run before this one (0, 1, 2, ... with no gaps)
  double t = 0;        // s since loop start: this tick's scheduled time (fixed
                       // rate; jumps by whole periods after an overrun) or its
                       // measured start (free run)
  double dt = 0;       // s: the period (fixed rate) or the measured time since
                       // the previous tick's start (free run; the nominal
                       // period on the first tick)
};

// The three phases of a tick, in this order, on the haptic thread. They are
// noexcept and must not allocate, lock, block or log synchronously: the loop
// arms the rt guard around them and reports what they did.
class TickHandler {
 public:
  virtual ~TickHandler();
  virtual void read(const TickContext& tick) noexcept = 0;      // devices -> state
  virtual void evaluate(const TickContext& tick) noexcept = 0;  // behaviour, fixtures, render
  virtual void write(const TickContext& tick) noexcept = 0;     // commands -> devices
  // [haptic-thread, before arming] Warm-up: touch caches and buffers, size
  // workspaces. May allocate; may throw (run() rethrows it).
  virtual void on_start() {}
  // [haptic-thread] An engine invariant failed during this tick (a
  // VFIX_DEMAND, core/check.hpp): the loop skips the tick's remaining
  // phases, calls this instead, and stops after it. Command every device to
  // its safe state: masters no force, slaves hold. The same rules as the
  // phases (no allocation, lock or throw). The default has no devices.
  virtual void fail_safe(const TickContext& tick) noexcept { (void)tick; }
  // [haptic-thread] The loop ends (a stop requested, the tick limit, the
  // duration): right after the last tick, on the same thread, so that every
  // device has its final zero or hold before any watchdog (a device's own,
  // the slave's, the guardian's) could see a silence, whatever the main
  // thread does before it deactivates them. Also the safe state, so the
  // default is fail_safe. Not called after fail_safe (an invariant): that
  // already was the last command.
  virtual void on_stop(const TickContext& tick) noexcept { fail_safe(tick); }
};

}  // namespace vfix
