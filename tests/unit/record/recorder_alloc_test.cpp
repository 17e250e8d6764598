// The haptic side of the recorder, checked: push() makes no allocation and
// takes no lock (counted by the vfix_rtguard interposer this executable
// carries), refuses when the ring is full and counts the drop. That it also
// returns at once is a timing bound, in tests/timing (and its cost a
// benchmark, vfix_recorder_bench).
#include <gtest/gtest.h>

#include "core/rt_guard.hpp"
#include "record/bag_reader.hpp"
#include "record/recorder.hpp"
#include "record_support.hpp"

namespace vfix::record::test {
namespace {

TEST(RecorderRealtime, PushNeitherAllocatesNorLocksAndCountsDrops) {
  ASSERT_TRUE(rt::available()) << "the test links the interposer; counting must work";
  ScratchDir dir;
  const auto p = dir / "rt.bag";
  std::string error;
  RecorderOptions o;
  o.ring_capacity = 1024;
  auto rec = Recorder::start(p, o, &error);
  ASSERT_TRUE(rec) << error;
  // Faster than any recorder drains: 20000 pushes in a burst overrun the
  // 1024-slot ring, and each push must still return at once.
  constexpr uint64_t kPushes = 20000;
  std::vector<ExplorationSample> samples;
  for (uint64_t i = 0; i < kPushes; ++i) samples.push_back(sample_at(i, 1.0 + 1e-6 * static_cast<double>(i)));
  uint64_t accepted = 0;
  rt::reset();
  {
    rt::ScopedArm armed;
    for (const ExplorationSample& s : samples) accepted += rec->push(s) ? 1 : 0;
  }
  const rt::Counts counts = rt::counts();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.frees, 0u);
  if (rt::features().locks) {
    EXPECT_EQ(counts.locks, 0u);
  }
  if (rt::features().throws) {
    EXPECT_EQ(counts.throws, 0u);
  }
  EXPECT_LT(accepted, kPushes) << "the burst was meant to overrun the ring";
  EXPECT_GE(accepted, 1024u);
  EXPECT_EQ(rec->dropped(), kPushes - accepted);
  ASSERT_TRUE(rec->stop(&error)) << error;
  const auto st = rec->status();
  EXPECT_EQ(st.pushed, accepted);
  EXPECT_EQ(st.dropped, kPushes - accepted);
  EXPECT_EQ(st.written, accepted);
  std::printf("[ info ] %llu of %llu pushes accepted, %llu dropped\n",
              static_cast<unsigned long long>(accepted), static_cast<unsigned long long>(kPushes),
              static_cast<unsigned long long>(st.dropped));

  // What was accepted is recorded, in order; a drop is a gap, not a stall.
  BagReadError read_error;
  const auto bag = read_bag(p, &read_error);
  ASSERT_TRUE(bag) << read_error.text();
  ASSERT_EQ(bag->samples.size(), accepted);
  for (std::size_t i = 1; i < bag->samples.size(); ++i)
    ASSERT_GT(bag->samples[i].tool_position_W[0], bag->samples[i - 1].tool_position_W[0]) << i;
}

}  // namespace
}  // namespace vfix::record::test
