// The Recorder with a pushing thread at about 1 kHz and the main thread
// reading the bag while it is being written: every pushed sample ends up in
// the closed bag in order, and the file is readable mid-recording with
// nothing older than the flush bound missing. Labelled "concurrency": the
// TSan preset runs it.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/clock.hpp"
#include "record/bag_reader.hpp"
#include "record/recorder.hpp"
#include "record_support.hpp"

namespace vfix::record::test {
namespace {

TEST(Recorder, RecordsEverySampleAndIsReadableWhileRecording) {
  ScratchDir dir;
  const auto p = dir / "live.bag";
  std::string error;
  auto rec = Recorder::start(p, {}, &error);
  ASSERT_TRUE(rec) << error;
  constexpr uint64_t kSamples = 1500;
  std::atomic<uint64_t> pushed{0};
  std::atomic<int64_t> last_push_ns{0};
  std::thread haptic([&] {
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
  // Mid-recording reads: the bag is unindexed and complete up to a flush
  // no more than the bound behind the newest push.
  int reads = 0;
  double worst_lag = 0;
  while (pushed.load(std::memory_order_acquire) < kSamples) {
    std::this_thread::sleep_for(std::chrono::milliseconds(97));
    const int64_t newest = last_push_ns.load(std::memory_order_acquire);
    const uint64_t n_pushed = pushed.load(std::memory_order_acquire);
    if (n_pushed < 200 || n_pushed == kSamples) continue;
    BagReadError read_error;
    const auto bag = read_bag(p, &read_error);
    ASSERT_TRUE(bag) << read_error.text();
    EXPECT_FALSE(bag->indexed);
    ASSERT_FALSE(bag->samples.empty());
    const double lag = static_cast<double>(newest) * 1e-9 - bag->samples.back().t;
    worst_lag = std::max(worst_lag, lag);
    // 100 ms is the promise; under TSan a flush is slower but no later.
    EXPECT_LT(lag, 0.100) << "after " << n_pushed << " samples";
    ++reads;
    const auto st = rec->status();
    EXPECT_EQ(st.state, RecorderState::recording);
    EXPECT_TRUE(st.error.empty());
  }
  haptic.join();
  EXPECT_GE(reads, 5);
  ASSERT_TRUE(rec->stop(&error)) << error;
  const auto st = rec->status();
  EXPECT_EQ(st.state, RecorderState::closed);
  EXPECT_EQ(st.pushed, kSamples);
  EXPECT_EQ(st.dropped, 0u);
  EXPECT_EQ(st.written, kSamples);
  EXPECT_GE(st.flushes, 20u);  // 1.5 s at one flush per 50 ms
  EXPECT_TRUE(rec->stop(&error)) << "stop is idempotent";
  std::printf("[ info ] %d mid-recording reads, worst lag of the file behind the newest push %.1f ms\n",
              reads, worst_lag * 1e3);

  BagReadError read_error;
  const auto bag = read_bag(p, &read_error);
  ASSERT_TRUE(bag) << read_error.text();
  EXPECT_TRUE(bag->indexed);
  ASSERT_EQ(bag->samples.size(), kSamples);
  for (uint64_t i = 0; i < kSamples; ++i) {
    const auto want = as_read(sample_at(i, bag->samples[i].t));
    ASSERT_EQ(bag->samples[i].tool_position_W, want.tool_position_W) << i;
    ASSERT_EQ(bag->samples[i].force_W, want.force_W) << i;
    ASSERT_EQ(bag->samples[i].in_contact, want.in_contact) << i;
    if (i) {
      ASSERT_GT(bag->samples[i].t, bag->samples[i - 1].t) << i;
    }
  }
}

TEST(Recorder, RefusesAFlushPeriodThatBreaksThePromise) {
  ScratchDir dir;
  std::string error;
  RecorderOptions o;
  o.flush_period = 0.2;
  EXPECT_FALSE(Recorder::start(dir / "x.bag", o, &error));
  EXPECT_NE(error.find("flush_period"), std::string::npos) << error;
  EXPECT_FALSE(Recorder::start("/nonexistent-dir/x.bag", {}, &error));
  EXPECT_NE(error.find("/nonexistent-dir/x.bag"), std::string::npos) << error;
}

}  // namespace
}  // namespace vfix::record::test
