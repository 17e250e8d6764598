// Structure and counts only: this runs on a shared, noisy 2-core machine, so
// nothing here asserts a latency or a miss count.
#include "loop/haptic_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/rt_guard.hpp"

#include "../../support/wait.hpp"

namespace {

using vfix::HapticLoop;
using vfix::LoopConfig;
using vfix::LoopReport;
using vfix::StopReason;
using vfix::TickContext;

// Records every call into storage sized before the run (the haptic thread
// must not allocate), read after run() returns.
class Recording : public vfix::TickHandler {
 public:
  struct Call {
    char phase;  // 'r', 'e', 'w'
    uint64_t index;
    double t;
    double dt;
  };
  explicit Recording(std::size_t max_ticks) : calls_(max_ticks * 3) {}

  void on_start() override { ++starts; }
  void read(const TickContext& c) noexcept override { log('r', c); }
  void evaluate(const TickContext& c) noexcept override { log('e', c); }
  void write(const TickContext& c) noexcept override { log('w', c); }

  std::size_t size() const { return n_; }
  const Call& operator[](std::size_t i) const { return calls_[i]; }
  bool overflowed() const { return overflow_; }
  int starts = 0;

 private:
  void log(char phase, const TickContext& c) noexcept {
    if (n_ == calls_.size()) {
      overflow_ = true;
      return;
    }
    calls_[n_++] = {phase, c.index, c.t, c.dt};
  }
  std::vector<Call> calls_;
  std::size_t n_ = 0;
  bool overflow_ = false;
};

LoopConfig fixed(double rate, uint64_t ticks) {
  LoopConfig c;
  c.rate_hz = rate;
  c.max_ticks = ticks;
  return c;
}

// Tick count exact, phases in order, index without gaps, t on the grid and
// strictly increasing, dt the period.
void expect_well_formed(const Recording& rec, const LoopReport& r, uint64_t ticks, double rate) {
  ASSERT_FALSE(rec.overflowed());
  EXPECT_EQ(r.ticks, ticks);
  ASSERT_EQ(rec.size(), ticks * 3);
  EXPECT_EQ(rec.starts, 1);
  double prev_t = -1;
  for (uint64_t k = 0; k < ticks; ++k) {
    const auto& a = rec[3 * k];
    const auto& b = rec[3 * k + 1];
    const auto& c = rec[3 * k + 2];
    ASSERT_EQ(a.phase, 'r');
    ASSERT_EQ(b.phase, 'e');
    ASSERT_EQ(c.phase, 'w');
    ASSERT_EQ(a.index, k);
    ASSERT_EQ(b.index, k);
    ASSERT_EQ(c.index, k);
    ASSERT_EQ(a.t, b.t);
    ASSERT_EQ(a.t, c.t);
    ASSERT_GT(a.t, prev_t) << "tick " << k;
    const double slots = a.t * rate;
    ASSERT_NEAR(slots, std::round(slots), 1e-6) << "t on the schedule grid";
    ASSERT_DOUBLE_EQ(a.dt, 1.0 / rate);
    prev_t = a.t;
  }
  EXPECT_EQ(rec[0].t, 0.0) << "the first tick is at t = 0";
  // Misses skip grid slots; the last tick's slot accounts for all of them.
  EXPECT_NEAR(prev_t * rate, double(ticks - 1 + r.skipped_deadlines), 1e-6);
  EXPECT_LE(r.deadline_misses, r.skipped_deadlines + 1) << "each miss but the last skips a deadline";
  EXPECT_EQ(r.read.count, ticks);
  EXPECT_EQ(r.evaluate.count, ticks);
  EXPECT_EQ(r.write.count, ticks);
  EXPECT_EQ(r.compute.count, ticks);
  EXPECT_EQ(r.jitter.count, ticks);
  EXPECT_GE(r.jitter.min_s, 0.0) << "never starts before its deadline";
  EXPECT_LE(r.compute.p50_s, r.compute.p99_s);
  EXPECT_LE(r.compute.p99_s, r.compute.max_s);
  EXPECT_LE(r.read.max_s, r.compute.max_s);
  uint64_t in_hist = 0;
  for (const auto& b : r.compute_histogram) in_hist += b.count;
  EXPECT_EQ(in_hist, ticks);
  EXPECT_EQ(r.stop_reason, StopReason::tick_limit);
  EXPECT_FALSE(r.free_run);
  EXPECT_EQ(r.target_rate_hz, rate);
  EXPECT_GT(r.achieved_rate_hz, 0.0);
  // The elapsed time covers at least the grid span of the ticks run.
  EXPECT_GE(r.elapsed_s, prev_t - 1e-9);
}

TEST(HapticLoop, RunsExactTickCountAt1kHz) {
  Recording rec(200);
  HapticLoop loop(fixed(1000, 200));
  const LoopReport r = loop.run(rec);
  expect_well_formed(rec, r, 200, 1000);
  EXPECT_FALSE(r.realtime_notes.empty());
}

TEST(HapticLoop, RunsExactTickCountAt10kHz) {
  Recording rec(2000);
  HapticLoop loop(fixed(10000, 2000));
  expect_well_formed(rec, loop.run(rec), 2000, 10000);
}

TEST(HapticLoop, StopsAfterTheConfiguredDuration) {
  Recording rec(100);
  LoopConfig c;
  c.rate_hz = 1000;
  c.seconds = 0.05;
  HapticLoop loop(c);
  const LoopReport r = loop.run(rec);
  EXPECT_EQ(r.stop_reason, StopReason::duration);
  EXPECT_EQ(r.ticks + r.skipped_deadlines, 50u) << "every slot at t < 50 ms was run or skipped";
  EXPECT_GE(r.ticks, 1u);
}

TEST(HapticLoop, FreeRunRunsBackToBack) {
  Recording rec(5000);
  LoopConfig c;
  c.free_run = true;
  c.max_ticks = 5000;
  HapticLoop loop(c);
  const LoopReport r = loop.run(rec);
  ASSERT_FALSE(rec.overflowed());
  EXPECT_EQ(r.ticks, 5000u);
  EXPECT_TRUE(r.free_run);
  EXPECT_EQ(r.target_rate_hz, 0.0);
  EXPECT_GT(r.achieved_rate_hz, 0.0);
  EXPECT_EQ(r.jitter.count, 0u) << "no deadlines in free run";
  EXPECT_EQ(r.deadline_misses, 0u);
  EXPECT_EQ(rec[0].t, 0.0);
  EXPECT_DOUBLE_EQ(rec[0].dt, 1.0 / c.rate_hz) << "nominal dt on the first tick";
  double prev_t = -1;
  for (std::size_t k = 0; k < 5000; ++k) {
    const auto& call = rec[3 * k];
    ASSERT_EQ(call.phase, 'r');
    ASSERT_EQ(call.index, k);
    ASSERT_GE(call.t, prev_t) << "measured time is monotone";
    if (k > 0) {
      ASSERT_NEAR(call.dt, call.t - prev_t, 1e-8) << "dt measures the tick-to-tick time";
    }
    prev_t = call.t;
  }
}

TEST(HapticLoop, FreeRunStopsAfterDuration) {
  struct Counting : vfix::TickHandler {
    void read(const TickContext& c) noexcept override {
      in_order = in_order && c.index == ticks;
      last_t = c.t;
    }
    void evaluate(const TickContext&) noexcept override {}
    void write(const TickContext&) noexcept override { ++ticks; }
    uint64_t ticks = 0;
    double last_t = 0;
    bool in_order = true;
  } counting;
  LoopConfig c;
  c.free_run = true;
  c.seconds = 0.02;
  HapticLoop loop(c);
  const LoopReport r = loop.run(counting);
  EXPECT_EQ(r.stop_reason, StopReason::duration);
  EXPECT_GE(r.ticks, 1u);
  EXPECT_EQ(counting.ticks, r.ticks);
  EXPECT_TRUE(counting.in_order);
  EXPECT_LT(counting.last_t, 0.02) << "no tick starts after the duration";
  EXPECT_GE(r.elapsed_s, counting.last_t);
}

TEST(HapticLoop, RequestStopFromAnotherThread) {
  // The stopper waits for ticks it has seen, not for a time: on a loaded
  // machine (or under TSan) the haptic thread may take long to start.
  struct Counting : vfix::TickHandler {
    void read(const TickContext&) noexcept override { reads.fetch_add(1, std::memory_order_relaxed); }
    void evaluate(const TickContext&) noexcept override {}
    void write(const TickContext&) noexcept override { writes.fetch_add(1, std::memory_order_relaxed); }
    std::atomic<uint64_t> reads{0}, writes{0};
  } counting;
  LoopConfig c;
  c.rate_hz = 1000;  // no tick or time limit: only request_stop ends it
  HapticLoop loop(c);
  bool saw_ticks = false;
  std::thread stopper([&] {
    saw_ticks = vfix::test::wait_until([&] { return counting.writes.load() >= 10; }, 60.0);
    loop.request_stop();
  });
  const LoopReport r = loop.run(counting);
  stopper.join();
  EXPECT_TRUE(saw_ticks) << "fewer than 10 ticks in 60 s";
  EXPECT_EQ(r.stop_reason, StopReason::requested);
  EXPECT_GE(r.ticks, 10u);
  EXPECT_EQ(counting.reads.load(), r.ticks);
  EXPECT_EQ(counting.writes.load(), r.ticks) << "the stop lands between ticks, never mid-tick";
  EXPECT_TRUE(loop.stop_requested());
}

TEST(HapticLoop, StopRequestedBeforeRunMeansZeroTicks) {
  Recording rec(10);
  HapticLoop loop(fixed(1000, 10));
  loop.request_stop();
  const LoopReport r = loop.run(rec);
  EXPECT_EQ(r.ticks, 0u);
  EXPECT_EQ(r.stop_reason, StopReason::requested);
  EXPECT_EQ(rec.starts, 1);
  EXPECT_EQ(r.elapsed_s, 0.0);
}

TEST(HapticLoop, OnStartExceptionIsRethrownByRun) {
  struct Failing : vfix::TickHandler {
    void on_start() override { throw std::runtime_error("device did not answer"); }
    void read(const TickContext&) noexcept override { ++ticks; }
    void evaluate(const TickContext&) noexcept override {}
    void write(const TickContext&) noexcept override {}
    int ticks = 0;
  } failing;
  HapticLoop loop(fixed(1000, 10));
  try {
    loop.run(failing);
    FAIL() << "expected the on_start exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "device did not answer");
  }
  EXPECT_EQ(failing.ticks, 0);
}

TEST(HapticLoop, OverrunsAreCountedAndRephased) {
  // Every 10th tick sleeps for 3.5 periods: it must be counted as a miss and
  // the next tick must land on the grid beyond it, not run late in a burst.
  struct Slow : vfix::TickHandler {
    void read(const TickContext&) noexcept override {}
    void evaluate(const TickContext& c) noexcept override {
      if (c.index % 10 == 5) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(3500);
        while (std::chrono::steady_clock::now() < until) {
        }
      }
    }
    void write(const TickContext& c) noexcept override { t[c.index] = c.t; }
    double t[40] = {};
  } slow;
  HapticLoop loop(fixed(1000, 40));
  const LoopReport r = loop.run(slow);
  EXPECT_EQ(r.ticks, 40u);
  EXPECT_GE(r.deadline_misses, 4u) << "ticks 5, 15, 25, 35 overran";
  EXPECT_GE(r.skipped_deadlines, 3u * 4u) << "each skipped at least 3 grid slots";
  for (int k = 5; k < 40; k += 10)
    EXPECT_GE(slow.t[k + 1] - slow.t[k], 4e-3 - 1e-9) << "tick " << k + 1 << " re-phased past the overrun";
}

// Busy-waits 3.5 ms, once: in tick number `index`, or (index < 0) in the
// first tick scheduled at or after slot `slot` (noise may skip that slot).
struct OverrunOnce : vfix::TickHandler {
  OverrunOnce(long index, long slot) : at_index(index), at_slot(slot) {}
  void read(const TickContext&) noexcept override {}
  void evaluate(const TickContext& c) noexcept override {
    const bool due = at_index >= 0 ? long(c.index) == at_index : std::lround(c.t * 1000) >= at_slot;
    if (due && !done) {
      done = true;
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(3500);
      while (std::chrono::steady_clock::now() < until) {
      }
    }
  }
  void write(const TickContext& c) noexcept override { last_t = c.t; }
  long at_index, at_slot;
  bool done = false;
  double last_t = -1;
};

TEST(HapticLoop, OverrunOfTheFinalTickSkipsNothingAfterTheRun) {
  OverrunOnce h(9, -1);  // the last tick
  HapticLoop loop(fixed(1000, 10));
  const LoopReport r = loop.run(h);
  EXPECT_EQ(r.ticks, 10u);
  EXPECT_GE(r.deadline_misses, 1u);
  EXPECT_NEAR(h.last_t * 1000, double(9 + r.skipped_deadlines), 1e-6);
}

TEST(HapticLoop, OverrunAtTheEndOfADurationSkipsOnlySlotsInsideIt) {
  OverrunOnce h(-1, 8);  // 10 slots; slot 8 (or later) overruns past the end
  LoopConfig c;
  c.rate_hz = 1000;
  c.seconds = 0.01;
  HapticLoop loop(c);
  const LoopReport r = loop.run(h);
  EXPECT_EQ(r.stop_reason, StopReason::duration);
  // If noise already overran past the end, slot 8 never ran: that overrun
  // tests the same clipping.
  EXPECT_GE(r.deadline_misses, 1u);
  EXPECT_EQ(r.ticks + r.skipped_deadlines, 10u);
}

TEST(HapticLoop, RejectsBadConfigWithAClearMessage) {
  auto message = [](LoopConfig c) -> std::string {
    try {
      HapticLoop loop(c);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  LoopConfig c;
  c.rate_hz = 50;
  EXPECT_EQ(message(c), "LoopConfig.rate_hz must be in [100, 20000] Hz, got 50");
  c.rate_hz = 25000;
  EXPECT_EQ(message(c), "LoopConfig.rate_hz must be in [100, 20000] Hz, got 25000");
  c.rate_hz = std::nan("");
  EXPECT_NE(message(c).find("LoopConfig.rate_hz must be in [100, 20000] Hz"), std::string::npos);
  c.rate_hz = 100;
  EXPECT_EQ(message(c), "(accepted)");
  c.rate_hz = 20000;
  EXPECT_EQ(message(c), "(accepted)");
  c.spin_s = -1e-6;
  EXPECT_NE(message(c).find("LoopConfig.spin_s"), std::string::npos);
  c.spin_s = 0;
  c.seconds = -1;
  EXPECT_NE(message(c).find("LoopConfig.seconds"), std::string::npos);
  c.seconds = 0;
  c.rt.fifo_priority = 0;
  EXPECT_NE(message(c).find("LoopConfig.rt.fifo_priority must be in [1, 99]"), std::string::npos);
  c.rt.fifo_priority = 80;
  c.rt.cpu = -2;
  EXPECT_NE(message(c).find("LoopConfig.rt.cpu"), std::string::npos);
}

TEST(HapticLoop, RealtimeRefusalsAreNotesNotErrors) {
  // Whether these are granted depends on the machine; either way the run
  // completes and each requested option has a note.
  Recording rec(20);
  LoopConfig c = fixed(1000, 20);
  c.rt.fifo = true;
  c.rt.lock_memory = true;
  c.rt.cpu = 0;
  HapticLoop loop(c);
  const LoopReport r = loop.run(rec);
  EXPECT_EQ(r.ticks, 20u);
  ASSERT_EQ(r.realtime_notes.size(), 4u) << "three options and the timer slack";
  const auto has = [&](const char* what) {
    for (const auto& n : r.realtime_notes)
      if (n.find(what) != std::string::npos &&
          (n.find(": applied") != std::string::npos || n.find(": refused: ") != std::string::npos))
        return true;
    return false;
  };
  EXPECT_TRUE(has("SCHED_FIFO priority 80"));
  EXPECT_TRUE(has("mlockall"));
  // "applied" is a claim about the kernel's state, not the call's return
  // (a sanitizer's mlockall returns 0 and locks nothing): while it held,
  // memory was locked. After the run the loop has unlocked it again.
  for (const auto& n : r.realtime_notes) {
    std::printf("[ realtime ] %s\n", n.c_str());
    if (n.find("mlockall") != std::string::npos && n.find(": applied") != std::string::npos) {
      EXPECT_NE(n.find(" kB locked)"), std::string::npos) << n;
    }
  }
  EXPECT_TRUE(has("CPU affinity 0"));
  EXPECT_TRUE(has("timer slack 1 ns"));
}

TEST(HapticLoop, ReportsCountingUnavailableWithoutTheInterposer) {
  // This executable does not link vfix_rtguard.
  Recording rec(5);
  HapticLoop loop(fixed(1000, 5));
  const LoopReport r = loop.run(rec);
  EXPECT_FALSE(r.rt_guard.available);
  EXPECT_EQ(r.rt_guard.allocations, 0u);
}

}  // namespace
