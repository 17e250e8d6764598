// A device's own no-write watchdog: hardware such as the dVRK keeps the
// last command forever, so when the engine stops writing (it stalled, or
// died between two ticks) for longer than the watchdog, a thread of the
// plugin's own puts the hardware at zero, once per silence.
//
// Threads: start/stop on the main thread; note_write and forget on the
// haptic thread (two atomic stores, no allocation, no lock); `on_silence`
// runs on the watchdog's thread, so it may only use what is safe from any
// thread (a sendto, atomics).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

namespace vfix::devio {

class WriteWatchdog {
 public:
  WriteWatchdog() = default;
  ~WriteWatchdog() { stop(); }
  WriteWatchdog(const WriteWatchdog&) = delete;
  WriteWatchdog& operator=(const WriteWatchdog&) = delete;

  // [main] Watch for `watchdog_s` seconds without a write, checking four
  // times a watchdog; until the first note_write it waits. `armed` (may be
  // empty) is asked first each time: false, nothing to guard (not active).
  void start(double watchdog_s, std::function<void()> on_silence,
             std::function<bool()> armed = {});
  // [main] Joins the thread.
  void stop();
  // [haptic] A write happened now.
  void note_write() noexcept;
  // [any] Wait for the next write before watching again (a new activation).
  void forget() noexcept { writes_seen_.store(false, std::memory_order_release); }

  static int64_t steady_ns() noexcept;

 private:
  void run(double watchdog_s);

  std::function<void()> on_silence_;
  std::function<bool()> armed_;
  std::atomic<bool> running_{false};
  std::atomic<bool> writes_seen_{false};
  std::atomic<int64_t> last_write_ns_{0};
  std::thread thread_;
};

}  // namespace vfix::devio
