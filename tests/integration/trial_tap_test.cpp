// The scene's trial tap (TeleopScene::set_trial_tap) on the simulated
// devices: every tick a sample with both devices, the setpoint, each
// fixture's own force and the trial monitor's events, and the haptic thread
// allocates, locks and throws nothing for it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "loop/haptic_loop.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "record/trial_sample.hpp"
#include "render/composition.hpp"
#include "scene/teleop_scene.hpp"
#include "scene/trial_event.hpp"

namespace {

using namespace vfix;
using namespace vfix::plugin;

// A spring toward `at` on every axis: a force wherever the tool is.
struct Spring {
  double at[3] = {0, 0, 0};
  double k = 20;
  static uint32_t eval(void* self, const vfix_fixture_input&, vfix_vf_element* out,
                       uint32_t capacity) noexcept {
    if (capacity == 0) return 0;
    const auto& s = *static_cast<Spring*>(self);
    vfix_vf_element e{};
    for (int i = 0; i < 9; i += 4) e.R_WC[i] = 1;
    for (int a = 0; a < 3; ++a) {
      e.p_WC[a] = s.at[a];
      e.k_pos[a] = e.k_neg[a] = s.k;
    }
    out[0] = e;
    return 1;
  }
};

// Preallocated: push copies into room reserved before the loop.
class Capture final : public record::TrialTap {
 public:
  explicit Capture(std::size_t n) { samples.reserve(n); }
  bool push(const record::TrialSample& s) noexcept override {
    if (samples.size() == samples.capacity()) return false;
    samples.push_back(s);
    return true;
  }
  std::vector<record::TrialSample> samples;
};

// The trial monitor's stand-in: events at fixed ticks, before the scene's
// evaluate, three at once at tick 700.
class Monitor final : public TickHandler {
 public:
  explicit Monitor(TeleopScene& s) : scene_(s) {}
  void on_start() override { scene_.on_start(); }
  void read(const TickContext& c) noexcept override { scene_.read(c); }
  void evaluate(const TickContext& c) noexcept override {
    if (c.index == 100) scene_.set_trial_event({TrialEventCode::start, 0});
    if (c.index == 500) scene_.set_trial_event({TrialEventCode::lap, 1});
    if (c.index == 700) {
      scene_.set_trial_event({TrialEventCode::lap, 2});
      scene_.set_trial_event({TrialEventCode::stop_laps, 0});
      scene_.set_trial_event({TrialEventCode::stop_key, 0});
    }
    if (c.index % 2 == 0) scene_.set_trial_perceived(Vec3(0.001 * static_cast<double>(c.index), 0, 0));
    scene_.evaluate(c);
  }
  void write(const TickContext& c) noexcept override { scene_.write(c); }
  void fail_safe(const TickContext& c) noexcept override { scene_.fail_safe(c); }

 private:
  TeleopScene& scene_;
};

TEST(TrialTap, EveryTickRecordedWithEachFixturesForceAndTheEvents) {
  Registry registry;
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
  Host host;
  std::string error;
  auto device = [&](const char* name, std::vector<std::string> sets) {
    const PluginEntry* e = registry.find(VFIX_KIND_DEVICE, name);
    EXPECT_NE(e, nullptr) << name;
    ParamSet ps(*e->desc);
    for (const auto& a : sets) EXPECT_TRUE(ps.parse_assignment(a, &error)) << error;
    auto d = DeviceInstance::create(*e, ps, host, &error);
    EXPECT_TRUE(d) << error;
    EXPECT_TRUE(d->configure(&error) && d->activate(&error)) << error;
    return d;
  };
  auto master = device("sim_master", {"trajectory=line", "point_a=(0,0,10)mm",
                                      "point_b=(60,0,10)mm", "period=0.2s", "delay=0s"});
  auto slave = device("sim_slave", {});
  ASSERT_TRUE(master && slave);

  // sum(gate(a), b): a only within 25 mm of its spring's point, so the
  // stamps must follow the gate as the tool moves along the line.
  Spring a{{0.010, 0, 0.010}, 30}, b{{0.030, 0.005, 0.0}, 15};
  render::Composition c;
  const auto g = c.gate(c.leaf({&a, &Spring::eval}, "near"), 0.025, 0.0);
  c.sum({g, c.leaf({&b, &Spring::eval}, "far")});

  constexpr uint64_t kTicks = 3000;
  TeleopScene scene(*master, &*slave, c);
  EXPECT_EQ(scene.trial_fixture_labels(), (std::vector<std::string>{"near", "far"}));
  Capture tap(kTicks);
  scene.set_trial_tap(&tap);
  Monitor monitor(scene);
  LoopConfig lc;
  lc.rate_hz = 10000;
  lc.max_ticks = kTicks;
  HapticLoop loop(lc);
  const LoopReport r = loop.run(monitor);
  ASSERT_EQ(r.ticks, kTicks);
  ASSERT_TRUE(r.rt_guard.available);
  EXPECT_EQ(r.rt_guard.allocations, 0u);
  EXPECT_EQ(r.rt_guard.frees, 0u);
  if (r.rt_guard.locks_counted) {
    EXPECT_EQ(r.rt_guard.locks, 0u);
  }
  ASSERT_EQ(tap.samples.size(), kTicks);
  EXPECT_EQ(scene.stats().trial_samples_dropped, 0u);

  const double limit = scene.master_force_limit();
  uint64_t both = 0, only_far = 0, compared = 0;
  std::vector<std::pair<uint64_t, std::string>> events;
  for (uint64_t i = 0; i < kTicks; ++i) {
    const record::TrialSample& s = tap.samples[i];
    SCOPED_TRACE("tick " + std::to_string(i));
    ASSERT_TRUE(s.has_slave);
    ASSERT_EQ(s.fixture_count, 2);
    EXPECT_EQ(s.mode, record::kNoTrialMode) << "no modes";
    const Vec3 fm(s.master_f[0], s.master_f[1], s.master_f[2]);
    const Vec3 f0(s.fixture_f[0][0], s.fixture_f[0][1], s.fixture_f[0][2]);
    const Vec3 f1(s.fixture_f[1][0], s.fixture_f[1][1], s.fixture_f[1][2]);
    const Vec3 p(s.master_p[0], s.master_p[1], s.master_p[2]);
    // The gate: `near` renders only within its distance.
    const double d = (p - Vec3(a.at[0], a.at[1], a.at[2])).norm();
    if (d > 0.0255) {
      EXPECT_EQ(f0.norm(), 0.0) << "gated out at " << d;
    }
    if (f0.norm() > 0) {
      ++both;
    } else {
      ++only_far;
    }
    // Each fixture's force is its own spring's (by hand).
    EXPECT_NEAR((f1 - 15 * (Vec3(b.at[0], b.at[1], b.at[2]) - p)).norm(), 0, 1e-9);
    // Below saturation, the fixtures' forces sum to the master's.
    if (fm.norm() < 0.99 * limit && i > 0) {
      EXPECT_NEAR((f0 + f1 - fm).norm(), 0, 1e-9);
      ++compared;
    }
    // The setpoint: the slave follows the master's position.
    EXPECT_EQ(s.setpoint_p, s.master_p);
    if (i % 2 == 0) {
      EXPECT_EQ(s.perceived[0], 0.001 * static_cast<double>(i));
    } else {
      EXPECT_TRUE(std::isnan(s.perceived[0]));
    }
    if (s.event_code != 0)
      events.emplace_back(i, trial_event_text({static_cast<TrialEventCode>(s.event_code), s.event_arg}));
  }
  EXPECT_GT(both, 50u);
  EXPECT_GT(only_far, 50u);
  EXPECT_GT(compared, kTicks / 2);
  // Set before the scene's evaluate: this tick's sample; three at once: one
  // per sample, in order.
  const std::vector<std::pair<uint64_t, std::string>> want = {
      {100, "start"}, {500, "lap 1"}, {700, "lap 2"}, {701, "stop: laps"}, {702, "stop: key"}};
  EXPECT_EQ(events, want);
}

TEST(TrialTap, WithoutATapEventsAreDropped) {
  Registry registry;
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
  Host host;
  std::string error;
  const PluginEntry* e = registry.find(VFIX_KIND_DEVICE, "sim_master");
  ASSERT_NE(e, nullptr);
  auto master = DeviceInstance::create(*e, ParamSet(*e->desc), host, &error);
  ASSERT_TRUE(master && master->configure(&error) && master->activate(&error)) << error;
  Spring a;
  render::Composition c;
  c.leaf({&a, &Spring::eval}, "only");
  TeleopScene scene(*master, nullptr, c);
  for (int i = 0; i < 20; ++i) scene.set_trial_event({TrialEventCode::start, 0});
  EXPECT_EQ(scene.stats().trial_events_dropped, 0u) << "no tap: nothing queued, nothing counted";
  Capture tap(4);
  scene.set_trial_tap(&tap);
  for (uint32_t i = 0; i < TeleopScene::kTrialEventQueue + 3; ++i)
    scene.set_trial_event({TrialEventCode::lap, static_cast<uint16_t>(i)});
  EXPECT_EQ(scene.stats().trial_events_dropped, 3u);
}

TEST(TrialTap, AtMostEightFixturesGetTopicsAndTheRestAreCounted) {
  // Ten distinct names and one name on two leaves (a fixture a script
  // uses in two modes' trees): the shared one is one fixture.
  Registry registry;
  Host host;
  std::string error;
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
  const PluginEntry* e = registry.find(VFIX_KIND_DEVICE, "sim_master");
  ASSERT_NE(e, nullptr);
  auto master = DeviceInstance::create(*e, ParamSet(*e->desc), host, &error);
  ASSERT_TRUE(master && master->configure(&error) && master->activate(&error)) << error;
  Spring s;
  render::Composition c;
  std::vector<render::Composition::NodeId> leaves;
  leaves.push_back(c.leaf({&s, &Spring::eval}, "shared"));
  // Spelled out: g++ 12 -O3 warns falsely (-Wrestrict) on "f" + to_string(i).
  for (const char* name : {"f0", "f1", "f2", "f3", "f4", "f5", "f6", "f7", "f8", "f9"})
    leaves.push_back(c.leaf({&s, &Spring::eval}, name));
  leaves.push_back(c.leaf({&s, &Spring::eval}, "shared"));
  leaves.push_back(c.leaf({&s, &Spring::eval}, "f9"));
  c.sum(leaves);
  TeleopScene scene(*master, nullptr, c);
  EXPECT_EQ(scene.trial_fixture_labels(),
            (std::vector<std::string>{"shared", "f0", "f1", "f2", "f3", "f4", "f5", "f6"}));
  EXPECT_EQ(scene.trial_fixtures_unrecorded(), 3u) << "f7, f8, f9 (f9 twice, counted once)";
}

// Every tick, with or without a trial tap (issue 21): each fixture leaf's
// force, whether it returned an element and whether its elements were
// rendered, and the totals; nothing allocated for them on the haptic thread.
class TickCapture final : public TickHandler {
 public:
  TickCapture(TeleopScene& s, std::size_t n) : scene_(s) { ticks.reserve(n); }
  void on_start() override { scene_.on_start(); }
  void read(const TickContext& c) noexcept override { scene_.read(c); }
  void evaluate(const TickContext& c) noexcept override {
    scene_.evaluate(c);
    if (ticks.size() == ticks.capacity()) return;
    const auto t = scene_.fixture_tick();
    Row r;
    for (std::size_t i = 0; i < t.size() && i < r.leaf.size(); ++i) r.leaf[i] = t[i];
    r.p = as_vec3(scene_.master_state().p_WT);
    r.f = as_vec3(scene_.master_command().f_T_W);
    ticks.push_back(r);
  }
  void write(const TickContext& c) noexcept override { scene_.write(c); }
  void fail_safe(const TickContext& c) noexcept override { scene_.fail_safe(c); }
  struct Row {
    std::array<FixtureTick, 2> leaf{};
    Vec3 p = Vec3::Zero(), f = Vec3::Zero();
  };
  std::vector<Row> ticks;

 private:
  TeleopScene& scene_;
};

TEST(FixtureTick, EachLeafsForceAndChoiceEveryTickWithoutATap) {
  Registry registry;
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
  Host host;
  std::string error;
  const PluginEntry* e = registry.find(VFIX_KIND_DEVICE, "sim_master");
  ASSERT_NE(e, nullptr);
  ParamSet ps(*e->desc);
  for (const char* a : {"trajectory=line", "point_a=(0,0,10)mm", "point_b=(60,0,10)mm",
                        "period=0.2s", "delay=0s"})
    ASSERT_TRUE(ps.parse_assignment(a, &error)) << error;
  auto master = DeviceInstance::create(*e, ps, host, &error);
  ASSERT_TRUE(master && master->configure(&error) && master->activate(&error)) << error;

  // priority(gate(near), far): near wins within 25 mm of its point, far
  // renders elsewhere; near returns an element everywhere (active), the
  // gate drops it beyond (not chosen).
  Spring a{{0.010, 0, 0.010}, 30}, b{{0.030, 0.005, 0.0}, 15};
  render::Composition c;
  const auto g = c.gate(c.leaf({&a, &Spring::eval}, "near"), 0.025, 0.0);
  const auto p = c.priority({g, c.leaf({&b, &Spring::eval}, "far")});
  constexpr uint64_t kTicks = 2000;
  TeleopScene scene(*master, nullptr, c);
  ASSERT_EQ(scene.fixture_tick().size(), 2u);
  TickCapture capture(scene, kTicks);
  LoopConfig lc;
  lc.rate_hz = 20000;
  lc.max_ticks = kTicks;
  HapticLoop loop(lc);
  const LoopReport r = loop.run(capture);
  ASSERT_EQ(r.ticks, kTicks);
  ASSERT_TRUE(r.rt_guard.available);
  EXPECT_EQ(r.rt_guard.allocations, 0u);
  ASSERT_EQ(capture.ticks.size(), kTicks);

  const double limit = scene.master_force_limit();
  uint64_t near_ticks = 0, far_ticks = 0;
  for (uint64_t i = 0; i < kTicks; ++i) {
    SCOPED_TRACE("tick " + std::to_string(i));
    const TickCapture::Row& row = capture.ticks[i];
    const FixtureTick& n = row.leaf[0];
    const FixtureTick& f = row.leaf[1];
    EXPECT_TRUE(n.active) << "near returns an element everywhere";
    EXPECT_NE(n.chosen, f.chosen) << "priority: exactly one renders";
    EXPECT_EQ(f.active, f.chosen) << "far is asked only when near's gate is shut";
    const Vec3 near_f = 30 * (Vec3(a.at[0], a.at[1], a.at[2]) - row.p);
    const Vec3 far_f = 15 * (Vec3(b.at[0], b.at[1], b.at[2]) - row.p);
    if (n.chosen) {
      ++near_ticks;
      if (near_f.norm() < limit) {
        EXPECT_NEAR((n.f_W - near_f).norm(), 0, 1e-9);
      }
      EXPECT_EQ(f.f_W.norm(), 0.0);
    } else {
      ++far_ticks;
      EXPECT_EQ(n.f_W.norm(), 0.0) << "gated out: rendered nothing";
      if (far_f.norm() < limit) {
        EXPECT_NEAR((f.f_W - far_f).norm(), 0, 1e-9);
      }
    }
    // One fixture renders at a time: its force is the master's.
    if (row.f.norm() < 0.99 * limit) {
      EXPECT_NEAR((n.f_W + f.f_W - row.f).norm(), 0, 1e-9);
    }
  }
  EXPECT_GT(near_ticks, 100u);
  EXPECT_GT(far_ticks, 100u);
  const auto stats = scene.fixture_stats();
  ASSERT_EQ(stats.size(), 2u);
  EXPECT_EQ(stats[0].active_ticks, kTicks);
  EXPECT_EQ(stats[0].chosen_ticks, near_ticks);
  EXPECT_EQ(stats[1].active_ticks, far_ticks);
  EXPECT_EQ(stats[1].chosen_ticks, far_ticks);
  EXPECT_EQ(stats[0].inert_ticks + stats[1].inert_ticks, 0u);
  EXPECT_GT(stats[1].force_max, 0.0);
  EXPECT_EQ(c.priority_evaluations(p), kTicks);
  EXPECT_EQ(c.priority_chosen(p)[0], near_ticks);
  EXPECT_EQ(c.priority_chosen(p)[1], far_ticks);
}

}  // namespace
