// The whole foundation scene (sim_master, sim_slave, wall, Algorithm 1,
// watchdog) for 10 000 ticks: after start-up, the haptic thread makes no
// allocation, takes no lock and throws nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <optional>
#include <string>
#include <thread>

#include "core/check.hpp"
#include "loop/haptic_loop.hpp"
#include "model/model_library.hpp"
#include "plugin/behavior_instance.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "render/composition.hpp"
#include "scene/mode_set.hpp"
#include "scene/teleop_scene.hpp"

#include "../support/wait.hpp"

namespace {

using namespace vfix;
using namespace vfix::plugin;

struct Scene {
  Registry registry;
  Host host;
  std::optional<DeviceInstance> master, slave;
  std::optional<FixtureInstance> wall;

  void build() {
    registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
    std::string error;
    auto device = [&](const char* name) {
      const PluginEntry* e = registry.find(VFIX_KIND_DEVICE, name);
      EXPECT_NE(e, nullptr) << name;
      auto d = DeviceInstance::create(*e, ParamSet(*e->desc), host, &error);
      EXPECT_TRUE(d) << error;
      EXPECT_TRUE(d->configure(&error)) << error;
      EXPECT_TRUE(d->activate(&error)) << error;
      return d;
    };
    master = device("sim_master");
    slave = device("sim_slave");
    const PluginEntry* w = registry.find(VFIX_KIND_FIXTURE, "wall");
    ASSERT_NE(w, nullptr);
    wall = FixtureInstance::create(*w, ParamSet(*w->desc), host, &error);
    ASSERT_TRUE(wall) << error;
  }
};

LoopReport run_scene(Scene& s, uint64_t ticks, double rate_hz) {
  TeleopScene scene(*s.master, &*s.slave, {&*s.wall});
  LoopConfig c;
  c.rate_hz = rate_hz;
  c.max_ticks = ticks;
  HapticLoop loop(c);
  LoopReport r = loop.run(scene);
  EXPECT_EQ(scene.stats().ticks, ticks);
  EXPECT_EQ(scene.stats().master_read_errors + scene.stats().master_write_errors +
                scene.stats().slave_read_errors + scene.stats().slave_write_errors,
            0u);
  return r;
}

TEST(SceneRealtime, TenThousandTicksWithoutAllocationLockOrThrow) {
  Scene s;
  s.build();
  ASSERT_FALSE(HasFailure());
  // 10 kHz keeps the test at one second; the path is the same as at 1 kHz.
  const LoopReport r = run_scene(s, 10000, 10000);
  EXPECT_EQ(r.ticks, 10000u);
  ASSERT_TRUE(r.rt_guard.available) << "the test links the interposer; counting must work";
  EXPECT_EQ(r.rt_guard.allocations, 0u);
  EXPECT_EQ(r.rt_guard.frees, 0u);
  if (r.rt_guard.locks_counted) {
    EXPECT_EQ(r.rt_guard.locks, 0u);
  }
  if (r.rt_guard.throws_counted) {
    EXPECT_EQ(r.rt_guard.throws, 0u);
  }
}

}  // namespace

namespace {

// Every bundled behaviour as a mode of one scene, the slave on the deformed
// phantom, switched round-robin from another thread while the loop runs:
// enter, evaluate and the ramps allocate, lock and throw nothing either.
TEST(SceneRealtime, BehavioursAndTheirSwitchesWithoutAllocationLockOrThrow) {
  model::ModelLibrary models;
  std::string error;
  model::SurfaceSource src;
  src.path = std::string(VFIX_ASSETS_DIR) + "/phantom.stl";
  ASSERT_NE(models.load_surface("surface", src, &error), nullptr) << error;
  src.path = std::string(VFIX_ASSETS_DIR) + "/phantom-deformed.ply";
  ASSERT_NE(models.load_surface("tissue", src, &error), nullptr) << error;
  Registry registry;
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
  Host host;
  host.set_models(&models);

  auto params = [&](vfix_kind kind, const char* name, std::vector<std::string> sets) {
    const PluginEntry* e = registry.find(kind, name);
    EXPECT_NE(e, nullptr) << name;
    ParamSet ps(*e->desc);
    for (const auto& a : sets) EXPECT_TRUE(ps.parse_assignment(a, &error)) << error;
    return std::make_pair(e, ps);
  };
  auto [me, mp] = params(VFIX_KIND_DEVICE, "sim_master",
                         {"trajectory=line", "point_a=(20,30,13)mm", "point_b=(40,30,13)mm"});
  auto [se, sp] = params(VFIX_KIND_DEVICE, "sim_slave",
                         {"environment=tissue", "initial_position=(30,30,15.5)mm"});
  auto master = DeviceInstance::create(*me, mp, host, &error);
  auto slave = DeviceInstance::create(*se, sp, host, &error);
  ASSERT_TRUE(master && slave) << error;
  ASSERT_TRUE(master->configure(&error) && master->activate(&error)) << error;
  ASSERT_TRUE(slave->configure(&error) && slave->activate(&error)) << error;
  auto [fe, fp] = params(VFIX_KIND_FIXTURE, "surface_following", {});
  auto fixture = FixtureInstance::create(*fe, fp, host, &error);
  ASSERT_TRUE(fixture) << error;

  std::deque<BehaviorInstance> behaviors;
  ModeSet modes(0.02);
  for (const char* name : {"model_mediated", "autonomous_scan", "position_following",
                           "force_bias", "palpation_overlay"}) {
    const bool has_surface = std::string(name) != "position_following";
    auto [be, bp] = params(VFIX_KIND_BEHAVIOR, name,
                           has_surface ? std::vector<std::string>{"surface=surface"}
                                       : std::vector<std::string>{});
    auto b = BehaviorInstance::create(*be, bp, host, &error);
    ASSERT_TRUE(b) << error;
    behaviors.push_back(std::move(*b));
    ASSERT_TRUE(modes.add(name, behaviors.back(), &error)) << error;
  }

  TeleopScene scene(*master, &*slave, {&*fixture});
  scene.set_modes(&modes);
  test::TickCounter counted(scene);
  LoopConfig c;
  c.rate_hz = 10000;
  c.max_ticks = 2'000'000;  // a bound, not the plan: the selector stops it
  HapticLoop loop(c);
  // Round-robin through every mode: each request once the previous switch
  // was performed and has run 1500 ticks (its ramp is 200), so that every
  // mode's enter, ramp and steady evaluation happen whatever the machine's
  // load; then a stop. The waits are on ticks and switches, never on time.
  std::atomic<bool> selector_ok{true};
  std::thread selector([&] {
    for (uint32_t i = 1; i <= modes.size() && selector_ok; ++i) {
      const uint64_t entered = i;  // the start mode counts as the first entry
      selector_ok = test::wait_until([&] { return modes.switches() >= entered; }, 60.0) &&
                    test::wait_until_ticks(counted, counted.ticks() + 1500, 60.0);
      if (i < modes.size()) modes.request(i);
    }
    loop.request_stop();
  });
  const LoopReport r = loop.run(counted);
  selector.join();
  EXPECT_TRUE(selector_ok) << "the loop stopped switching or ticking for 60 s";
  EXPECT_EQ(r.stop_reason, StopReason::requested);
  EXPECT_EQ(scene.stats().mode_entries, modes.size());
  EXPECT_EQ(scene.stats().behavior_rejected, 0u);
  ASSERT_TRUE(r.rt_guard.available);
  EXPECT_EQ(r.rt_guard.allocations, 0u);
  EXPECT_EQ(r.rt_guard.frees, 0u);
  if (r.rt_guard.locks_counted) {
    EXPECT_EQ(r.rt_guard.locks, 0u);
  }
  if (r.rt_guard.throws_counted) {
    EXPECT_EQ(r.rt_guard.throws, 0u);
  }
}

}  // namespace

namespace {

// An engine invariant failing inside a real scene's tick (planted in a
// composition leaf, where an engine bug would sit): the master's last
// command is no force, the slave's is hold, the loop stops after the tick
// and says where; the haptic thread allocated, locked and threw nothing.
struct PlantedLeaf {
  uint64_t calls = 0;
  uint64_t fail_at = 0;
  int line = 0;
  static uint32_t evaluate(void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                           uint32_t capacity) noexcept {
    auto& p = *static_cast<PlantedLeaf*>(self);
    const uint64_t call = p.calls++;
    p.line = __LINE__ + 1;
    if (!VFIX_DEMAND(call != p.fail_at, "planted at call ", call)) return 0;
    if (capacity == 0) return 0;
    // A spring 10 mm above the tool: a force of about 1 N on the hand.
    vfix_vf_element e{};
    store_identity(e.R_WC);
    for (int a = 0; a < 3; ++a) {
      e.p_WC[a] = in.p_WT[a];
      e.k_pos[a] = e.k_neg[a] = 100;
    }
    e.p_WC[2] += 0.01;
    out[0] = e;
    return 1;
  }
};

TEST(SceneInvariant, AFailureInATickZeroesTheMasterHoldsTheSlaveAndStops) {
  Scene s;
  s.build();
  ASSERT_FALSE(HasFailure());
  PlantedLeaf planted;
  planted.fail_at = 500;
  render::Composition composition;
  composition.leaf(render::ElementSource{&planted, &PlantedLeaf::evaluate}, "planted");
  TeleopScene scene(*s.master, &*s.slave, composition);
  LoopConfig c;
  c.rate_hz = 10000;
  c.max_ticks = 100000;
  HapticLoop loop(c);
  const LoopReport r = loop.run(scene);

  EXPECT_EQ(r.stop_reason, StopReason::invariant);
  EXPECT_EQ(r.ticks, 501u);
  EXPECT_GT(scene.stats().master_force_max, 0.5) << "the spring pushed before the failure";
  EXPECT_EQ(scene.master_command().mode, VFIX_CMD_NONE) << "no force";
  EXPECT_EQ(as_vec3(scene.master_command().f_T_W).norm(), 0.0);
  EXPECT_EQ(scene.slave_command().mode, VFIX_CMD_NONE) << "hold";
  EXPECT_EQ(scene.stats().master_write_errors + scene.stats().slave_write_errors, 0u)
      << "the zero commands reached the devices";
  EXPECT_EQ(r.invariant_failure,
            "invariant failed at tests/integration/scene_alloc_test.cpp:" +
                std::to_string(planted.line) + ": call != p.fail_at (planted at call 500)");
  ASSERT_TRUE(r.rt_guard.available);
  EXPECT_EQ(r.rt_guard.allocations, 0u);
  EXPECT_EQ(r.rt_guard.frees, 0u);
  if (r.rt_guard.locks_counted) {
    EXPECT_EQ(r.rt_guard.locks, 0u);
  }
  if (r.rt_guard.throws_counted) {
    EXPECT_EQ(r.rt_guard.throws, 0u);
  }
}

}  // namespace
