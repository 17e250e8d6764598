// The telemetry's latest cell with several readers: every reader gets whole
// ticks (never a mix of two), in order, while the writer publishes without
// waiting; presses are not lost. TSan runs it (label concurrency).
#include "scene/telemetry.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace {

using vfix::Telemetry;
using vfix::TelemetrySample;

// Every field a reader checks carries the tick, so a torn copy shows.
void fill(TelemetrySample& s, uint64_t tick) {
  const double v = static_cast<double>(tick);
  s.tick = tick;
  s.t = v * 1e-3;
  s.master_f_W = vfix::Vec3(v, -v, 2 * v);
  s.master_R_WT[8] = v;
  s.slave_R_WT[0] = v;
  s.element_total = s.element_count = static_cast<uint32_t>(tick % (vfix::kMaxTelemetryElements + 1));
  for (uint32_t i = 0; i < s.element_count; ++i) {
    s.elements[i].p_WC[0] = v;
    s.elements[i].a_neg[2] = v + i;
    s.element_leaf[i] = static_cast<uint16_t>(tick & 0x7FFF);
  }
  s.fixture_count = vfix::kMaxTelemetryFixtures;
  for (uint32_t k = 0; k < s.fixture_count; ++k) s.fixtures[k].f_W = vfix::Vec3(v, k, 0);
}

bool whole(const TelemetrySample& s) {
  const double v = static_cast<double>(s.tick);
  if (s.t != v * 1e-3 || s.master_f_W != vfix::Vec3(v, -v, 2 * v)) return false;
  if (s.master_R_WT[8] != v || s.slave_R_WT[0] != v) return false;
  if (s.element_count != s.tick % (vfix::kMaxTelemetryElements + 1)) return false;
  for (uint32_t i = 0; i < s.element_count; ++i)
    if (s.elements[i].p_WC[0] != v || s.elements[i].a_neg[2] != v + i ||
        s.element_leaf[i] != (s.tick & 0x7FFF))
      return false;
  for (uint32_t k = 0; k < s.fixture_count; ++k)
    if (s.fixtures[k].f_W != vfix::Vec3(v, k, 0)) return false;
  return true;
}

TEST(Telemetry, NothingBeforeTheFirstPublish) {
  auto t = std::make_unique<Telemetry>();
  TelemetrySample s;
  s.tick = 77;
  EXPECT_FALSE(t->latest(s, Telemetry::kView));
  EXPECT_EQ(s.tick, 77u);
}

TEST(Telemetry, EachReaderSeesTheLatestAndAgain) {
  auto t = std::make_unique<Telemetry>();
  TelemetrySample s;
  for (uint64_t k = 1; k <= 10; ++k) {
    fill(t->begin_publish(), k);
    t->commit_publish();
  }
  for (uint32_t r = 0; r < Telemetry::kReaders; ++r) {
    ASSERT_TRUE(t->latest(s, r));
    EXPECT_EQ(s.tick, 10u);
    EXPECT_TRUE(whole(s));
    ASSERT_TRUE(t->latest(s, r)) << "no tick since: the same sample again";
    EXPECT_EQ(s.tick, 10u);
  }
  EXPECT_EQ(t->published(), 10u);
  EXPECT_FALSE(t->latest(s, Telemetry::kReaders)) << "no such reader slot";
}

TEST(Telemetry, ReadersNeverSeeATornOrOlderTick) {
  auto t = std::make_unique<Telemetry>();
  constexpr uint64_t kTicks = 60000;
  std::atomic<bool> done{false};
  std::atomic<uint32_t> presses_seen{0};
  std::atomic<uint64_t> reads[Telemetry::kReaders] = {0, 0, 0, 0};
  std::vector<uint64_t> bad(Telemetry::kReaders, 0);
  std::vector<std::thread> readers;
  for (uint32_t r = 0; r < Telemetry::kReaders; ++r) {
    readers.emplace_back([&, r] {
      TelemetrySample s;
      uint64_t last = 0;
      while (!done.load(std::memory_order_acquire)) {
        if (!t->latest(s, r)) continue;
        reads[r].fetch_add(1, std::memory_order_relaxed);
        if (!whole(s) || s.tick < last) ++bad[r];
        last = s.tick;
        if (r == 0) presses_seen.fetch_or(t->take_master_presses());
      }
    });
  }
  // At least kTicks, and until every reader has read often while the
  // writer runs (threads start late on a loaded machine).
  auto all_read = [&] {
    for (const auto& n : reads)
      if (n.load(std::memory_order_relaxed) < 500) return false;
    return true;
  };
  uint64_t k = 1;
  for (; k <= kTicks || (!all_read() && k < 50 * kTicks); ++k) {
    TelemetrySample& s = t->begin_publish();
    fill(s, k);
    // One short press of button 2 at tick 30000: a reader must see it.
    s.master_buttons = k == 30000 ? 2u : 0u;
    t->commit_publish();
  }
  done.store(true, std::memory_order_release);
  for (std::thread& th : readers) th.join();
  presses_seen.fetch_or(t->take_master_presses());
  for (uint32_t r = 0; r < Telemetry::kReaders; ++r) {
    EXPECT_GT(reads[r], 0u) << "reader " << r;
    EXPECT_EQ(bad[r], 0u) << "reader " << r << " saw a torn or older tick";
  }
  EXPECT_EQ(presses_seen.load(), 2u);
  TelemetrySample s;
  ASSERT_TRUE(t->latest(s, Telemetry::kSpare));
  EXPECT_EQ(s.tick, k - 1);
}

}  // namespace
