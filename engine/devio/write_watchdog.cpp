#include "devio/write_watchdog.hpp"

#include <chrono>

namespace vfix::devio {

int64_t WriteWatchdog::steady_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void WriteWatchdog::start(double watchdog_s, std::function<void()> on_silence,
                          std::function<bool()> armed) {
  stop();
  on_silence_ = std::move(on_silence);
  armed_ = std::move(armed);
  writes_seen_.store(false, std::memory_order_release);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this, watchdog_s] { run(watchdog_s); });
}

void WriteWatchdog::stop() {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void WriteWatchdog::note_write() noexcept {
  last_write_ns_.store(steady_ns(), std::memory_order_release);
  writes_seen_.store(true, std::memory_order_release);
}

void WriteWatchdog::run(double watchdog_s) {
  const auto nap = std::chrono::microseconds(static_cast<int64_t>(watchdog_s * 1e6 / 4) + 1);
  const int64_t limit_ns = static_cast<int64_t>(watchdog_s * 1e9);
  bool fired = false;  // once per silence
  while (running_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(nap);
    if ((armed_ && !armed_()) || !writes_seen_.load(std::memory_order_acquire)) {
      fired = false;
      continue;
    }
    if (steady_ns() - last_write_ns_.load(std::memory_order_acquire) <= limit_ns) {
      fired = false;
      continue;
    }
    if (fired) continue;
    fired = true;
    if (on_silence_) on_silence_();
  }
}

}  // namespace vfix::devio
