// ModeSet: modes by name, switch requests from any thread, performed by the
// haptic thread between ticks (here: the rig's simulated ticks on this
// thread, requests from another; TSan runs it, label concurrency).
#include "rig.hpp"

#include "../support/wait.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

namespace vfix::behtest {
namespace {

TEST(ModeSet, NamesAndRequests) {
  Rig rig;
  std::string why;
  const plugin::PluginEntry* e = rig.registry.find(VFIX_KIND_BEHAVIOR, "position_following");
  ASSERT_NE(e, nullptr);
  auto a = plugin::BehaviorInstance::create(*e, plugin::ParamSet(*e->desc), rig.host, &why);
  ASSERT_TRUE(a) << why;
  ModeSet modes(0.25);
  EXPECT_EQ(modes.ramp_time(), 0.25);
  EXPECT_EQ(modes.add("follow", *a, &why), 0u);
  EXPECT_EQ(modes.add("other", *a, &why), 1u);
  EXPECT_FALSE(modes.add("follow", *a, &why));
  EXPECT_EQ(why, "mode 'follow' is defined twice");
  EXPECT_EQ(modes.find("other"), 1u);
  EXPECT_FALSE(modes.find("nope"));
  EXPECT_EQ(modes.active(), ModeSet::kNone);
  EXPECT_EQ(modes.requested(), 0u);  // the first mode is the start mode
  EXPECT_TRUE(modes.request("other"));
  EXPECT_EQ(modes.requested(), 1u);
  EXPECT_FALSE(modes.request(7));
  EXPECT_FALSE(modes.request("nope"));
  EXPECT_EQ(modes.requested(), 1u);
  EXPECT_THROW(ModeSet(0.0), std::invalid_argument);
  EXPECT_THROW(ModeSet(-1.0), std::invalid_argument);
}

TEST(ModeSetConcurrency, RequestsFromAnotherThreadArePerformedBetweenTicks) {
  Rig rig;
  const Vec3 start = tissue_at(rig, Vec3(0.03, 0.03, 0.03)).p + Vec3(0, 0, 0.0035);  // ball 0.5 mm above
  char buf[96];
  std::snprintf(buf, sizeof buf, "initial_position=(%.4f,%.4f,%.4f)mm", 1e3 * start.x(),
                1e3 * start.y(), 1e3 * start.z());
  rig.master({"trajectory=hold", "centre=(30,30,14)mm"});
  rig.slave({"environment=tissue", buf});
  rig.fixture("surface_following");
  rig.behavior("model_mediated", {"surface=surface"});
  rig.behavior("position_following");
  rig.behavior("autonomous_scan", {"surface=surface"});
  rig.start(0.01);
  // Each round the selector asks for two modes back to back (the latest
  // wins) and waits until the haptic side runs the second, so the rounds
  // progress with the ticks, not with a sleep; the next round's requests
  // then land during that switch's ramp. The ticks run until 12 rounds
  // are done, however the scheduler shares the machine (bounded by 600 s
  // of simulated time).
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> requests{0}, rounds{0};
  std::atomic<bool> selector_ok{true};
  std::thread selector([&] {
    for (uint32_t i = 0; !stop.load(); ++i) {
      rig.modes().request(i % 3);
      rig.modes().request((i + 1) % 3);
      requests.fetch_add(2, std::memory_order_relaxed);
      const uint32_t want = (i + 1) % 3;
      if (!test::wait_until([&] { return stop.load() || rig.modes().active() == want; }, 120.0))
        selector_ok = false;
      rounds.fetch_add(1, std::memory_order_release);
    }
  });
  uint32_t changes = 0, last = ModeSet::kNone;
  double simulated = 0;
  while (rounds.load(std::memory_order_acquire) < 12 && simulated < 600.0) {
    rig.run(0.05, [&](const Sample& s) {
      ASSERT_LT(s.active_mode, 3u);
      if (s.active_mode != last) ++changes;
      last = s.active_mode;
    });
    simulated += 0.05;
  }
  stop.store(true);
  selector.join();
  EXPECT_TRUE(selector_ok) << "a requested mode was not entered within 120 s";
  EXPECT_GE(rounds.load(), 12u) << "in " << simulated << " s of ticks";
  EXPECT_GT(requests.load(), 10u);
  EXPECT_GT(changes, 3u);
  EXPECT_EQ(rig.scene().stats().mode_entries, rig.modes().switches());
  EXPECT_EQ(rig.scene().stats().behavior_rejected, 0u);
}

}  // namespace
}  // namespace vfix::behtest
