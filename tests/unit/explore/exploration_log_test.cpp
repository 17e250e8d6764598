#include "explore/exploration_log.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace vfix::explore {
namespace {

TapSample tap(double t, uint32_t mode, double fz) {
  TapSample s;
  s.t = t;
  s.tool_W[2] = 0.01;
  s.force_W[2] = fz;
  s.mode = mode;
  return s;
}

TEST(ExplorationLog, GathersEachModesStreamFromAnotherThread) {
  ExplorationLog log({}, 1024);
  log.start();
  std::thread producer([&] {
    for (int i = 0; i < 3000; ++i) {
      while (!log.tap_push(tap(i * 1e-3, i < 1000 ? 0u : 1u, 0.7))) std::this_thread::yield();
    }
  });
  producer.join();
  log.flush();
  EXPECT_EQ(log.count(0), 1000u);
  EXPECT_EQ(log.count(1), 2000u);
  // A new mode starts a new moving average: its first 29 samples are not yet in contact.
  EXPECT_EQ(log.contacts(1), 2000u - 29u);
  const auto s = log.samples(1);
  ASSERT_EQ(s.size(), 2000u);
  EXPECT_DOUBLE_EQ(s.front().t, 1.0);
  EXPECT_TRUE(s.back().in_contact);
  log.stop();
}

TEST(ExplorationLog, AFullRingDropsAndCountsInsteadOfWaiting) {
  ExplorationLog log({}, 16);  // not started: nothing drains
  int accepted = 0;
  for (int i = 0; i < 100; ++i) accepted += log.tap_push(tap(i, 0, 0.7)) ? 1 : 0;
  EXPECT_EQ(accepted, 16);
  EXPECT_EQ(log.drops(), 84u);
  log.flush();  // drains on the caller when not started
  EXPECT_EQ(log.count(0), 16u);
}

TEST(ExplorationLog, ReadingsWithNoActiveModeAreAStreamOfTheirOwn) {
  // ~0u is "no mode active" (a `vfix run --record` without behaviours, or
  // before the start mode): it once matched the drain's "no stream yet"
  // value, no stream was made, and the drain threw std::out_of_range from
  // map::at on its thread (std::terminate).
  constexpr uint32_t kNone = ~0u;
  std::vector<uint32_t> sunk;
  ExplorationLog log({}, 1024);
  log.set_sink([&](const ExplorationSample& s) { sunk.push_back(s.mode); });
  log.start();
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(log.tap_push(tap(i * 1e-3, i < 200 ? kNone : 0u, 0.7)));
  log.flush();
  log.stop();
  EXPECT_EQ(log.count(kNone), 200u);
  EXPECT_EQ(log.count(0), 100u);
  ASSERT_EQ(sunk.size(), 300u);
  EXPECT_EQ(sunk.front(), kNone);
  EXPECT_EQ(sunk.back(), 0u);
}

}  // namespace
}  // namespace vfix::explore
