// The Recorder with a pushing thread and the main thread reading the bag
// while it is being written: every pushed sample ends up in the closed bag
// in order, and the file is readable mid-recording, holding exactly the
// samples flushed so far. Labelled "concurrency": the TSan preset runs it.
//
// The pushes come in three batches, each released once the previous one is
// on disk: the test waits for what it checks (the recorder's written
// count), never for a time. How far behind the newest push the file may be
// (100 ms) and how often the recorder flushes are timing bounds: they are
// in tests/timing, alone on the machine.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "record/bag_reader.hpp"
#include "record/recorder.hpp"
#include "record_support.hpp"

#include "../../support/wait.hpp"

namespace vfix::record::test {
namespace {

TEST(Recorder, RecordsEverySampleAndIsReadableWhileRecording) {
  ScratchDir dir;
  const auto p = dir / "live.bag";
  std::string error;
  auto rec = Recorder::start(p, {}, &error);
  ASSERT_TRUE(rec) << error;
  constexpr uint64_t kBatch = 500, kBatches = 3, kSamples = kBatch * kBatches;
  std::atomic<uint64_t> released{0};  // batches the pusher may push
  std::atomic<uint64_t> pushed{0};
  std::atomic<bool> abandon{false};
  std::thread haptic([&] {
    for (uint64_t b = 0; b < kBatches; ++b) {
      const bool go = vfix::test::wait_until(
          [&] { return released.load(std::memory_order_acquire) > b || abandon.load(); }, 120.0);
      if (!go || abandon.load()) return;
      for (uint64_t i = b * kBatch; i < (b + 1) * kBatch; ++i)
        if (rec->push(sample_at(i, 1.0 + 1e-3 * static_cast<double>(i))))
          pushed.fetch_add(1, std::memory_order_release);
    }
  });
  auto written = [&] { return rec->status().written; };
  for (uint64_t b = 0; b < kBatches; ++b) {
    released.store(b + 1, std::memory_order_release);
    const uint64_t want = (b + 1) * kBatch;
    const bool on_disk = vfix::test::wait_until([&] { return written() >= want; }, 60.0);
    EXPECT_TRUE(on_disk) << "batch " << b << ": " << written() << " of " << want
                         << " samples written after 60 s";
    if (!on_disk) break;
    // Mid-recording: an unindexed bag with every sample written so far, in
    // order, and nothing else.
    BagReadError read_error;
    const auto bag = read_bag(p, &read_error);
    ASSERT_TRUE(bag) << read_error.text();
    EXPECT_FALSE(bag->indexed);
    ASSERT_EQ(bag->samples.size(), want) << "batch " << b;
    for (uint64_t i = 0; i < want; ++i)
      ASSERT_EQ(bag->samples[i].tool_position_W, as_read(sample_at(i, 0)).tool_position_W) << i;
    const auto st = rec->status();
    EXPECT_EQ(st.state, RecorderState::recording);
    EXPECT_TRUE(st.error.empty());
  }
  abandon.store(true);
  haptic.join();
  ASSERT_TRUE(rec->stop(&error)) << error;
  const auto st = rec->status();
  EXPECT_EQ(st.state, RecorderState::closed);
  EXPECT_EQ(st.pushed, kSamples);
  EXPECT_EQ(pushed.load(), kSamples);
  EXPECT_EQ(st.dropped, 0u);
  EXPECT_EQ(st.written, kSamples);
  EXPECT_GE(st.flushes, kBatches) << "each batch was flushed before the next was pushed";
  EXPECT_TRUE(rec->stop(&error)) << "stop is idempotent";

  BagReadError read_error;
  const auto bag = read_bag(p, &read_error);
  ASSERT_TRUE(bag) << read_error.text();
  EXPECT_TRUE(bag->indexed);
  ASSERT_EQ(bag->samples.size(), kSamples);
  for (uint64_t i = 0; i < kSamples; ++i) {
    const auto want = as_read(sample_at(i, bag->samples[i].t));
    ASSERT_NEAR(bag->samples[i].t, 1.0 + 1e-3 * static_cast<double>(i), 1e-9) << i;
    ASSERT_EQ(bag->samples[i].tool_position_W, want.tool_position_W) << i;
    ASSERT_EQ(bag->samples[i].force_W, want.force_W) << i;
    ASSERT_EQ(bag->samples[i].in_contact, want.in_contact) << i;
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
