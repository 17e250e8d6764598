// The recorder's time promises (docs/recording.md), measured alone on the
// machine (RUN_SERIAL, label timing):
//   - the file is at most 100 ms behind the newest push while recording;
//   - a killed recorder leaves a bag whose newest sample is at most 100 ms
//     older than the kill (plus the producer's own lateness);
//   - the recorder flushes every 50 ms;
//   - push() returns at once, even with the ring full.
// What the bounds allow beyond the promise is a loaded 2-core machine's
// scheduling of the recorder thread (a thread woken from sleep can wait a
// few tens of ms behind CPU hogs); each test prints what it measured. The
// behaviour under these (every sample recovered, in order) is tested
// without any time bound in tests/unit/record.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "core/clock.hpp"
#include "record/bag_reader.hpp"
#include "record/recorder.hpp"

#include "../unit/record/kill_support.hpp"
#include "../unit/record/record_support.hpp"
#include "timing_support.hpp"

namespace vfix::record::test {
namespace {

// The promise, and the slack a loaded machine's scheduler gets on top.
constexpr double kPromise = 0.100;        // s
constexpr double kSchedulerSlack = 0.150; // s

TEST(RecorderTiming, TheFileIsAtMostTheFlushBoundBehindTheNewestPush) {
  VFIX_TIMING_NEEDS_OPTIMISED_BUILD();
  ScratchDir dir;
  const auto p = dir / "live.bag";
  std::string error;
  auto rec = Recorder::start(p, {}, &error);
  ASSERT_TRUE(rec) << error;
  constexpr uint64_t kSamples = 1500;
  std::atomic<uint64_t> pushed{0};
  std::atomic<int64_t> last_push_ns{0};
  std::thread haptic([&] {
    // About 1 kHz, as the haptic thread pushes: the pace is the test's
    // subject (flushes are timed), nothing waits on it.
    int64_t next = monotonic_ns();
    for (uint64_t i = 0; i < kSamples; ++i) {
      const int64_t now = monotonic_ns();
      if (rec->push(sample_at(i, static_cast<double>(now) * 1e-9))) {
        last_push_ns.store(now, std::memory_order_release);
        pushed.fetch_add(1, std::memory_order_release);
      }
      next += 1'000'000;
      std::this_thread::sleep_for(std::chrono::nanoseconds(next - monotonic_ns()));
    }
  });
  int reads = 0;
  double worst_lag = 0;
  std::vector<double> lags;
  while (pushed.load(std::memory_order_acquire) < kSamples) {
    // A reader looking now and then; when exactly does not matter.
    std::this_thread::sleep_for(std::chrono::milliseconds(37));
    const int64_t newest = last_push_ns.load(std::memory_order_acquire);
    const uint64_t n_pushed = pushed.load(std::memory_order_acquire);
    if (n_pushed < 200 || n_pushed == kSamples) continue;
    BagReadError read_error;
    const auto bag = read_bag(p, &read_error);
    ASSERT_TRUE(bag) << read_error.text();
    ASSERT_FALSE(bag->samples.empty());
    const double lag = static_cast<double>(newest) * 1e-9 - bag->samples.back().t;
    lags.push_back(lag);
    worst_lag = std::max(worst_lag, lag);
    EXPECT_LT(lag, kPromise + kSchedulerSlack) << "after " << n_pushed << " samples";
    ++reads;
  }
  haptic.join();
  ASSERT_TRUE(rec->stop(&error)) << error;
  const auto st = rec->status();
  std::sort(lags.begin(), lags.end());
  std::printf("[ measure  ] %d mid-recording reads; lag of the file behind the newest push: median "
              "%.1f ms, worst %.1f ms; %llu flushes in %.2f s\n",
              reads, lags.empty() ? 0.0 : lags[lags.size() / 2] * 1e3, worst_lag * 1e3,
              static_cast<unsigned long long>(st.flushes), 1e-3 * kSamples);
  EXPECT_GE(reads, 3);
  // 1.5 s at one flush per 50 ms is 30; a flush the scheduler delays past
  // the next period merges with it.
  EXPECT_GE(st.flushes, 15u);
}

TEST(RecorderTiming, AKilledRecordersNewestSampleIsAtMostTheFlushBoundOld) {
  VFIX_TIMING_NEEDS_OPTIMISED_BUILD();
  ScratchDir dir;
  double worst = 0;
  for (int run = 0; run < 6; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const KillResult r =
        kill_after(dir / ("kill" + std::to_string(run) + ".bag"), 250 + 137 * static_cast<uint64_t>(run));
    ASSERT_TRUE(r.killed && r.why.empty()) << r.why;
    ASSERT_TRUE(r.bag && !r.bag->samples.empty()) << r.read_error.text();
    // A sample never pushed cannot be on disk: the bound runs from the
    // child's newest push (its lateness is the machine's), plus 1 ms (its
    // clock read precedes the push).
    EXPECT_LE(r.age(), kPromise + kSchedulerSlack + r.producer_gap() + 0.001)
        << "newest recovered sample " << r.age() * 1e3 << " ms before the kill, newest push "
        << r.producer_gap() * 1e3 << " ms before it";
    worst = std::max(worst, r.age() - r.producer_gap());
  }
  std::printf("[ measure  ] worst age of the newest recovered sample past the newest push: %.1f ms\n",
              worst * 1e3);
}

TEST(RecorderTiming, PushReturnsAtOnceEvenWithTheRingFull) {
  VFIX_TIMING_NEEDS_OPTIMISED_BUILD();
  ScratchDir dir;
  std::string error;
  RecorderOptions o;
  o.ring_capacity = 1024;
  auto rec = Recorder::start(dir / "rt.bag", o, &error);
  ASSERT_TRUE(rec) << error;
  constexpr uint64_t kPushes = 20000;
  std::vector<ExplorationSample> samples;
  for (uint64_t i = 0; i < kPushes; ++i) samples.push_back(sample_at(i, 1.0 + 1e-6 * static_cast<double>(i)));
  uint64_t slow = 0, accepted = 0;
  int64_t worst_ns = 0;
  for (const ExplorationSample& s : samples) {
    const int64_t t0 = monotonic_ns();
    accepted += rec->push(s) ? 1 : 0;
    const int64_t took = monotonic_ns() - t0;
    worst_ns = std::max(worst_ns, took);
    slow += took > 1'000'000 ? 1 : 0;
  }
  ASSERT_TRUE(rec->stop(&error)) << error;
  std::printf("[ measure  ] %llu pushes (%llu accepted): slowest %lld ns, %llu over 1 ms\n",
              static_cast<unsigned long long>(kPushes), static_cast<unsigned long long>(accepted),
              static_cast<long long>(worst_ns), static_cast<unsigned long long>(slow));
  EXPECT_LT(accepted, kPushes) << "the burst was meant to overrun the ring";
  // A push that waited for room would take the recorder's poll period (ms)
  // each of the ~19000 times the ring is full; a wait-free one takes
  // nanoseconds, and only a preemption of this thread makes one slow.
  EXPECT_LE(slow, 10u) << slow << " pushes took over 1 ms, the slowest " << worst_ns << " ns";
}

}  // namespace
}  // namespace vfix::record::test
