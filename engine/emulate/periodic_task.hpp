// A periodic task on its own thread, as a cisst mtsTaskPeriodic or a
// Simulink Real-Time model runs: `step(t)` every `period` seconds on
// absolute deadlines (a late step does not shift the ones after it), t in
// seconds since start(), until stop(). What the emulators run on.
#pragma once

#include <atomic>
#include <functional>
#include <thread>

namespace vfix::emulate {

class PeriodicTask {
 public:
  PeriodicTask() = default;
  ~PeriodicTask() { stop(); }
  PeriodicTask(const PeriodicTask&) = delete;
  PeriodicTask& operator=(const PeriodicTask&) = delete;

  // [main] Starts the thread; false when already running or period <= 0.
  bool start(double period, std::function<void(double t)> step);
  // [main] Joins the thread after its current step.
  void stop();
  bool running() const noexcept { return thread_.joinable(); }
  // [any] Steps taken, and steps that began after the next one was due.
  uint64_t steps() const noexcept { return steps_.load(std::memory_order_relaxed); }
  uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }

 private:
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> steps_{0}, overruns_{0};
};

}  // namespace vfix::emulate
