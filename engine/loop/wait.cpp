#include "loop/wait.hpp"

#include <time.h>

#include <cerrno>

#include "core/clock.hpp"

namespace vfix {
namespace {

inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();  // lets a sibling hyper-thread run while we spin
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace

void wait_until(int64_t deadline_ns, int64_t spin_ns) noexcept {
  const int64_t wake_ns = deadline_ns - spin_ns;
  if (monotonic_ns() < wake_ns) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(wake_ns / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(wake_ns % 1'000'000'000);
    // A signal only interrupts the sleep; the absolute time stays the same.
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }
  while (monotonic_ns() < deadline_ns) cpu_relax();
}

}  // namespace vfix
