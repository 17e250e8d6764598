#include "emulate/periodic_task.hpp"

#include <chrono>

namespace vfix::emulate {

bool PeriodicTask::start(double period, std::function<void(double)> step) {
  if (thread_.joinable() || !(period > 0) || !step) return false;
  stop_.store(false);
  steps_.store(0);
  overruns_.store(0);
  thread_ = std::thread([this, period, step = std::move(step)] {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const auto dt = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
    auto next = t0;
    while (!stop_.load(std::memory_order_acquire)) {
      step(std::chrono::duration<double>(Clock::now() - t0).count());
      steps_.fetch_add(1, std::memory_order_relaxed);
      next += dt;
      const auto now = Clock::now();
      if (now > next) {
        overruns_.fetch_add(1, std::memory_order_relaxed);
        next = now;  // catch up once, do not burst
      }
      std::this_thread::sleep_until(next);
    }
  });
  return true;
}

void PeriodicTask::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

}  // namespace vfix::emulate
