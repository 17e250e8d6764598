// The script's rules at run time (scene/rules.hpp) against the real scene:
// the simulated devices and behaviours stepped in simulated time, the
// RuleRunner stepped every 10 ticks as the behaviour-selection thread does
// at 100 Hz, and the Telemetry between them. Plus the telemetry's triple
// buffer under a real writer and reader thread (TSan runs that one).
#include "rig.hpp"

#include "scene/rules.hpp"
#include "scene/telemetry.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

namespace vfix::behtest {
namespace {

// A rig with the rules' runner stepped every `every` ticks.
struct RuleRig {
  Rig rig;
  Telemetry telemetry;
  std::unique_ptr<RuleRunner> runner;
  int stops = 0;

  void start(std::vector<RuleSpec> rules, double ramp = 0.05) {
    rig.start(ramp);
    rig.scene().set_telemetry(&telemetry);
    RuleRunner::Actions actions;
    actions.stop = [this] { ++stops; };
    runner = std::make_unique<RuleRunner>(std::move(rules), rig.modes(), rig.models, actions);
  }
  // Runs `seconds`, stepping the rules every 10 ms; the firings' times.
  std::vector<RuleFiring> run(double seconds) {
    std::vector<RuleFiring> all;
    int k = 0;
    rig.run(seconds, [&](const Sample&) {
      if (++k % 10 != 0) return;
      for (const RuleFiring& f : runner->step(telemetry)) all.push_back(f);
    });
    return all;
  }
};

RuleSpec rule(Trigger trigger, std::vector<Action> actions, std::vector<std::string> in = {}) {
  RuleSpec r;
  r.trigger = std::move(trigger);
  r.actions = std::move(actions);
  r.in_modes = std::move(in);
  r.origin = SpecOrigin{"test.vfx", 7, 1};
  return r;
}

TEST(Telemetry, LatestSampleAndPressEdges) {
  Telemetry t;
  TelemetrySample s;
  EXPECT_FALSE(t.latest(s));
  TelemetrySample in;
  in.tick = 1;
  in.master_buttons = VFIX_BUTTON_COAG;
  t.publish(in);
  in.tick = 2;  // still held: no new press
  t.publish(in);
  in.tick = 3;
  in.master_buttons = 0;
  t.publish(in);
  ASSERT_TRUE(t.latest(s));
  EXPECT_EQ(s.tick, 3u);
  ASSERT_TRUE(t.latest(s));  // no new tick: the same sample again
  EXPECT_EQ(s.tick, 3u);
  EXPECT_EQ(t.take_master_presses(), VFIX_BUTTON_COAG);
  EXPECT_EQ(t.take_master_presses(), 0u);
  in.master_buttons = VFIX_BUTTON_COAG | VFIX_BUTTON_CLUTCH;  // pressed again, and another
  t.publish(in);
  EXPECT_EQ(t.take_master_presses(), VFIX_BUTTON_COAG | VFIX_BUTTON_CLUTCH);
  EXPECT_EQ(t.take_slave_presses(), 0u);
}

TEST(TelemetryConcurrency, ReaderAlwaysSeesOneWholeTick) {
  Telemetry t;
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    TelemetrySample s;
    for (uint64_t k = 1; !stop.load(std::memory_order_relaxed); ++k) {
      s.tick = k;
      s.t = static_cast<double>(k);
      s.master_p_W = Vec3::Constant(static_cast<double>(k));
      s.slave_f_W = Vec3::Constant(-static_cast<double>(k));
      s.master_buttons = (k / 7) % 2 != 0 ? VFIX_BUTTON_COAG : 0u;
      t.publish(s);
    }
  });
  uint64_t last = 0, reads = 0, presses = 0;
  TelemetrySample s;
  while (reads < 20000) {
    if (!t.latest(s)) continue;
    ++reads;
    const double k = static_cast<double>(s.tick);
    ASSERT_EQ(s.t, k);
    ASSERT_EQ(s.master_p_W, Vec3::Constant(k));
    ASSERT_EQ(s.slave_f_W, Vec3::Constant(-k));
    ASSERT_GE(s.tick, last);  // never older than what was read before
    last = s.tick;
    if (t.take_master_presses() != 0) ++presses;
  }
  stop.store(true);
  writer.join();
  EXPECT_GT(last, 0u);
  EXPECT_GT(presses, 0u);
}

TEST(Rules, APedalShorterThanThePeriodFiresOnceAndSwitches) {
  RuleRig r;
  // Held for 3 ms: between two of the rules' 10 ms periods.
  r.rig.master({"trajectory=hold", "centre=(30,30,20)mm", "press_button=1", "press_at=0.5s",
                "press_for=0.003s"});
  r.rig.slave();  // free space
  r.rig.behavior("position_following");
  r.rig.behavior("force_bias", {"normal_bias=0N"});
  r.start({rule(ButtonEvent{"master", 1}, {SwitchAction{"force_bias"}})});
  const auto fired = r.run(1.0);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_NEAR(fired[0].t, 0.5, 0.011);
  EXPECT_EQ(r.rig.modes().active(), 1u);
  EXPECT_EQ(r.runner->fire_counts()[0], 1u);
}

TEST(Rules, AButtonOfAnotherBitOrTheSlaveDoesNotFire) {
  RuleRig r;
  r.rig.master({"press_button=1", "press_at=0.1s"});
  r.rig.slave();  // free space
  r.rig.behavior("position_following");
  r.start({rule(ButtonEvent{"master", 0}, {StopAction{}}),
           rule(ButtonEvent{"slave", 1}, {StopAction{}})});
  EXPECT_TRUE(r.run(0.5).empty());
  EXPECT_EQ(r.stops, 0);
}

// Height of the a-priori surface (what the fixtures render) above (x, y).
double surface_z(const Rig& rig, double x, double y) {
  vfix_surface_point sp{};
  sp.struct_size = sizeof sp;
  const double q[3] = {x, y, 0.05};
  EXPECT_EQ(rig.models.find("surface")->closest_surface(q, nullptr, &sp), 0);
  return sp.p_W[2];
}

std::string mm3(const char* name, double x, double y, double z) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s=(%.4f,%.4f,%.4f)mm", name, 1e3 * x, 1e3 * y, 1e3 * z);
  return buf;
}

TEST(Rules, ConditionsFireOnTheirEdgeNotWhileTheyHold) {
  RuleRig r;
  // The hand moves up and down through the surface, 2 s a round trip: the
  // fixture's force on the master rises above 0.3 N once per descent and
  // stays there for a good part of a second.
  const double z = surface_z(r.rig, 0.03, 0.03);
  r.rig.master({"trajectory=line", mm3("point_a", 0.03, 0.03, z + 0.006),
                mm3("point_b", 0.03, 0.03, z - 0.004), "period=2s", "delay=0s"});
  r.rig.slave();  // free space
  r.rig.fixture("surface_following");
  r.rig.behavior("position_following");
  r.start({rule(Condition{Quantity::kForce, "master", "", Compare::kGreater, 0.3},
                {StopAction{}})});
  // The rule must fire exactly on the rising edges of what it samples (the
  // force commanded on the tick before each 10 ms period).
  int periods_true = 0, edges = 0, k = 0;
  bool was = false;
  r.rig.run(4.5, [&](const Sample& s) {
    if (++k % 10 != 0) return;
    r.runner->step(r.telemetry);
    const bool now = s.f_master_cmd.norm() > 0.3;
    periods_true += now ? 1 : 0;
    edges += now && !was ? 1 : 0;
    was = now;
  });
  EXPECT_GE(edges, 2);
  EXPECT_EQ(r.stops, edges);
  EXPECT_GT(periods_true, 5 * edges) << "the condition held far longer than it fired";
}

TEST(Rules, TimersFireOnceAndInModesGuard) {
  RuleRig r;
  r.rig.master();
  r.rig.slave();  // free space
  r.rig.behavior("position_following");
  r.rig.behavior("force_bias", {"normal_bias=0N"});
  r.start({
      rule(TimerEvent{0.3}, {SwitchAction{"force_bias"}}),
      // Armed only in force_bias: mode_time counts from its entry at ~0.3 s.
      rule(Condition{Quantity::kModeTime, "", "", Compare::kGreaterEqual, 0.2},
           {SwitchAction{"position_following"}}, {"force_bias"}),
      // Never armed: no mode of that name is active when it could fire.
      rule(TimerEvent{0.1}, {StopAction{}}, {"force_bias"}),
  });
  const auto fired = r.run(1.2);
  // In order: the timer (0.3 s) switches to force_bias; in the next period
  // the third rule, armed by force_bias (and t > 0.1 s long since), fires on
  // entering it and stops; 0.2 s into force_bias the second switches back.
  ASSERT_EQ(fired.size(), 3u);
  EXPECT_EQ(fired[0].rule, 0u);
  EXPECT_NEAR(fired[0].t, 0.3, 0.011);
  EXPECT_EQ(fired[1].rule, 2u);
  EXPECT_NEAR(fired[1].t, 0.31, 0.011);
  EXPECT_EQ(fired[2].rule, 1u);
  EXPECT_NEAR(fired[2].t, 0.51, 0.021);
  EXPECT_EQ(r.runner->fire_counts(), (std::vector<uint64_t>{1, 1, 1}));  // timers: once
  EXPECT_EQ(r.stops, 1);
  EXPECT_EQ(r.rig.modes().active(), 0u);
}

TEST(Rules, DoneOfAScanSwitchesBack) {
  RuleRig r;
  const Vec3 start = tissue_at(r.rig, Vec3(0.03, 0.03, 0.03)).p + Vec3(0, 0, 0.0035);
  char buf[96];
  std::snprintf(buf, sizeof buf, "initial_position=(%.4f,%.4f,%.4f)mm", 1e3 * start.x(),
                1e3 * start.y(), 1e3 * start.z());
  r.rig.master({"trajectory=hold", "centre=(30,30,20)mm"});
  r.rig.slave({"environment=tissue", buf});
  r.rig.behavior("autonomous_scan",
                 {"surface=surface", "width=2mm", "height=0mm", "speed=2mm/s"});
  r.rig.behavior("position_following");
  r.start({rule(DoneEvent{"autonomous_scan"}, {SwitchAction{"position_following"}})});
  const auto fired = r.run(6.0);
  ASSERT_EQ(fired.size(), 1u) << "the 2 mm line at 2 mm/s is done within a few seconds";
  EXPECT_GT(fired[0].t, 1.0);
  EXPECT_EQ(r.rig.modes().active(), 1u);
}

TEST(Rules, DistanceToAModel) {
  RuleRig r;
  // The master's hand descends from 8 mm above the surface to 2 mm below
  // and back: the distance crosses 3 mm on the way down (and again later).
  const double z = surface_z(r.rig, 0.03, 0.03);
  r.rig.master({"trajectory=line", mm3("point_a", 0.03, 0.03, z + 0.008),
                mm3("point_b", 0.03, 0.03, z - 0.002), "period=4s", "delay=0s"});
  r.rig.slave();  // free space
  r.rig.behavior("position_following");
  r.start({rule(Condition{Quantity::kDistance, "master", "surface", Compare::kLess, 0.003},
                {StopAction{}})});
  // Fired exactly when the tool came within 3 mm (by the test's own query
  // of the same model), once.
  double first = -1, d_prev = 1;
  int k = 0;
  r.rig.run(3.0, [&](const Sample& s) {
    if (++k % 10 != 0) return;
    vfix_surface_point sp{};
    sp.struct_size = sizeof sp;
    const double q[3] = {s.p_master.x(), s.p_master.y(), s.p_master.z()};
    ASSERT_EQ(r.rig.models.find("surface")->closest_surface(q, nullptr, &sp), 0);
    const double d = (s.p_master - Vec3(sp.p_W[0], sp.p_W[1], sp.p_W[2])).norm();
    const bool fired = !r.runner->step(r.telemetry).empty();
    EXPECT_EQ(fired, d < 0.003 && d_prev >= 0.003) << "t " << s.t << " d " << d;
    if (fired && first < 0) first = s.t;
    d_prev = d;
  });
  EXPECT_GT(first, 0.0);
  EXPECT_EQ(r.stops, 1);
}

TEST(Rules, UnresolvedNamesAreRefusedAndUpdatesWithoutAHandlerReported) {
  RuleRig r;
  r.rig.master();
  r.rig.slave();  // free space
  r.rig.behavior("position_following");
  r.rig.start(0.05);
  RuleRunner::Actions none;
  EXPECT_THROW(RuleRunner({rule(DoneEvent{"nope"}, {StopAction{}})}, r.rig.modes(),
                          r.rig.models, none),
               std::invalid_argument);
  EXPECT_THROW(RuleRunner({rule(TimerEvent{1}, {SwitchAction{"nope"}})}, r.rig.modes(),
                          r.rig.models, none),
               std::invalid_argument);
  EXPECT_THROW(RuleRunner({rule(Condition{Quantity::kDistance, "master", "nope",
                                          Compare::kLess, 1},
                                {StopAction{}})},
                          r.rig.modes(), r.rig.models, none),
               std::invalid_argument);
  try {
    RuleRunner({rule(ButtonEvent{"arm", 0}, {StopAction{}})}, r.rig.modes(), r.rig.models, none);
    FAIL() << "a device other than master/slave must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "test.vfx:7:1: rule: no device named 'arm'");
  }
  r.rig.scene().set_telemetry(&r.telemetry);
  RuleRunner runner({rule(TimerEvent{0.01}, {UpdateAction{"surface", {}, "position_following"}})},
                    r.rig.modes(), r.rig.models, none);
  r.rig.run(0.05);
  EXPECT_EQ(runner.step(r.telemetry).size(), 1u);
  ASSERT_EQ(runner.errors().size(), 1u);
  EXPECT_EQ(runner.errors()[0],
            "test.vfx:7:1: rule: update(surface) has no model updater in this run");
}

}  // namespace
}  // namespace vfix::behtest
