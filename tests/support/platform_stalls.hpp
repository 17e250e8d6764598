// Freezes of the machine itself, seen from a real-time thread per CPU.
//
// Why: the CI machine is a 2-vCPU virtual machine whose kernel runs with
// preemption "none"; a SCHED_FIFO 95 thread there that only sleeps 1 ms at a
// time has been measured waking 5-20 ms late under a compile load and, twice
// in 4 minutes, 100 ms late (once on both CPUs at once: the host paused the VM).
// A test that asserts that no 24 ms watchdog acts over fifty real-time runs
// cannot tell such a freeze from a stall of the engine by looking at the
// engine alone. This monitor can: one thread per CPU, pinned, SCHED_FIFO
// above every engine thread (the haptic thread is 80, the guardian 90),
// waking every millisecond and noting each wake-up later than a threshold
// as a freeze [from, to] on CLOCK_MONOTONIC (the engine's clock). Nothing
// in the engine's process can delay it; the machine can.
//
// Threads: [test-thread] everything public; the monitor threads are its own.
#pragma once

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace vfix::test {

class PlatformStalls {
 public:
  struct Freeze {
    int cpu = -1;
    // The deadline the monitor missed, and when it ran again: the freeze
    // is at least this long (it began between the previous wake-up and the
    // deadline), so what it is taken to explain is never overstated.
    int64_t from_ns = 0;
    int64_t to_ns = 0;
    double ms() const { return static_cast<double>(to_ns - from_ns) * 1e-6; }
  };

  // Wake-ups later than `late_ns` count as freezes.
  explicit PlatformStalls(int64_t late_ns = 3'000'000) : late_ns_(late_ns) {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) != 0) CPU_SET(0, &set);
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
      if (CPU_ISSET(cpu, &set)) threads_.emplace_back([this, cpu] { watch(cpu); });
    // Until every monitor runs (and knows whether it is real-time).
    while (started_.load() < static_cast<int>(threads_.size())) std::this_thread::yield();
  }
  ~PlatformStalls() {
    stop_.store(true);
    for (std::thread& t : threads_) t.join();
  }
  PlatformStalls(const PlatformStalls&) = delete;
  PlatformStalls& operator=(const PlatformStalls&) = delete;

  static int64_t now_ns() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  }

  // Every monitor got SCHED_FIFO (without it a freeze is also the
  // scheduler's choice, and the engine's haptic thread is not real-time
  // either).
  bool realtime() const { return realtime_.load() == static_cast<int>(threads_.size()); }

  // The freezes that overlap [from, to].
  std::vector<Freeze> within(int64_t from_ns, int64_t to_ns) const {
    std::lock_guard<std::mutex> lock(m_);
    std::vector<Freeze> out;
    for (std::size_t i = 0; i < std::min(count_, kMax); ++i)
      if (seen_[i].to_ns > from_ns && seen_[i].from_ns < to_ns) out.push_back(seen_[i]);
    return out;
  }
  // How much of [from, to] some CPU spent frozen (the union over CPUs).
  int64_t frozen_ns(int64_t from_ns, int64_t to_ns) const {
    std::vector<Freeze> f = within(from_ns, to_ns);
    std::sort(f.begin(), f.end(), [](const Freeze& a, const Freeze& b) { return a.from_ns < b.from_ns; });
    int64_t total = 0, end = from_ns;
    for (const Freeze& x : f) {
      const int64_t a = std::max(x.from_ns, end), b = std::min(x.to_ns, to_ns);
      if (b > a) total += b - a;
      end = std::max(end, b);
    }
    return total;
  }
  // The longest freeze overlapping [from, to], 0 without one.
  int64_t longest_ns(int64_t from_ns, int64_t to_ns) const {
    int64_t longest = 0;
    for (const Freeze& f : within(from_ns, to_ns)) longest = std::max(longest, f.to_ns - f.from_ns);
    return longest;
  }
  static std::string describe(const std::vector<Freeze>& f) {
    std::string s;
    for (const Freeze& x : f)
      s += (s.empty() ? "" : ", ") + std::to_string(x.ms()).substr(0, 5) + " ms on cpu " + std::to_string(x.cpu);
    return s.empty() ? "none" : s;
  }

 private:
  static constexpr std::size_t kMax = 4096;
  static constexpr int64_t kPeriodNs = 1'000'000;

  void watch(int cpu) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    pthread_setaffinity_np(pthread_self(), sizeof one, &one);
    sched_param p{};
    p.sched_priority = 95;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0) realtime_.fetch_add(1);
    started_.fetch_add(1);
    int64_t last = now_ns();
    while (!stop_.load(std::memory_order_relaxed)) {
      const int64_t deadline = last + kPeriodNs;
      timespec ts{};
      ts.tv_sec = static_cast<time_t>(deadline / 1'000'000'000);
      ts.tv_nsec = static_cast<long>(deadline % 1'000'000'000);
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      const int64_t woke = now_ns();
      if (woke - deadline > late_ns_) {
        std::lock_guard<std::mutex> lock(m_);
        seen_[count_ % kMax] = Freeze{cpu, deadline, woke};
        ++count_;
      }
      last = woke;
    }
  }

  const int64_t late_ns_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::atomic<int> started_{0};
  std::atomic<int> realtime_{0};
  mutable std::mutex m_;
  std::array<Freeze, kMax> seen_{};
  std::size_t count_ = 0;
};

}  // namespace vfix::test
