// The loop's side of the guardian (LoopConfig::heartbeat_ns): it beats
// after every tick and says "not ticking" once its final command is out.
#include "loop/haptic_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>

namespace {

using vfix::HapticLoop;
using vfix::LoopConfig;
using vfix::StopReason;
using vfix::TickContext;

struct Counting : vfix::TickHandler {
  std::atomic<int64_t>* beat = nullptr;
  uint64_t writes = 0, fail_safes = 0, on_stops = 0;
  int64_t beat_seen_in_read = 0;
  void read(const TickContext& c) noexcept override {
    if (c.index == 5 && beat != nullptr) beat_seen_in_read = beat->load();
  }
  void evaluate(const TickContext&) noexcept override {}
  void write(const TickContext&) noexcept override { ++writes; }
  void fail_safe(const TickContext&) noexcept override { ++fail_safes; }
  void on_stop(const TickContext&) noexcept override { ++on_stops; }
};

LoopConfig config(std::atomic<int64_t>* beat) {
  LoopConfig c;
  c.sim_time = true;
  c.max_ticks = 20;
  c.heartbeat_ns = beat;
  return c;
}

TEST(GuardianLoop, BeatsEveryTickAndEndsNotTicking) {
  std::atomic<int64_t> beat{0};
  Counting h;
  h.beat = &beat;
  HapticLoop loop(config(&beat));
  const auto r = loop.run(h);
  EXPECT_EQ(r.stop_reason, StopReason::tick_limit);
  EXPECT_GT(h.beat_seen_in_read, 0) << "no beat after the first ticks";
  EXPECT_EQ(beat.load(), 0) << "the loop ended but still says it ticks";
  EXPECT_EQ(h.writes, 20u);
  EXPECT_EQ(h.on_stops, 1u);
  EXPECT_EQ(h.fail_safes, 0u);
}

}  // namespace
