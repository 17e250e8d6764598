// The whole foundation scene (sim_master, sim_slave, wall, Algorithm 1,
// watchdog) for 10 000 ticks: after start-up, the haptic thread makes no
// allocation, takes no lock and throws nothing.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "loop/haptic_loop.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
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
