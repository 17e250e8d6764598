// The whole foundation scene (sim_master, sim_slave, wall, Algorithm 1,
// watchdog) for 10 000 ticks: after start-up, the haptic thread makes no
// allocation, takes no lock and throws nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <thread>

#include "loop/haptic_loop.hpp"
#include "model/model_library.hpp"
#include "plugin/behavior_instance.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "scene/mode_set.hpp"
#include "scene/teleop_scene.hpp"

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
  LoopConfig c;
  c.rate_hz = 10000;
  c.max_ticks = 20000;
  HapticLoop loop(c);
  std::atomic<bool> running{true};
  std::thread selector([&] {
    uint32_t next = 1;
    while (running.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(150));
      modes.request(next++ % modes.size());
    }
  });
  const LoopReport r = loop.run(scene);
  running.store(false);
  selector.join();
  EXPECT_EQ(r.ticks, 20000u);
  EXPECT_GE(scene.stats().mode_entries, 4u);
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
