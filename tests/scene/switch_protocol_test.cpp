// The swap protocol of scene/scene_switch.hpp, stepped by hand on one
// thread (the loop's own test is scene_switch_test.cpp): one offer at a time,
// withdrawn or taken at the start of a tick, never both.
#include <gtest/gtest.h>

#include "loop/tick.hpp"
#include "scene/scene_build.hpp"
#include "scene/scene_switch.hpp"
#include "specs.hpp"

namespace vfix::scenetest {
namespace {

TEST(SceneSwitchProtocol, OfferWithdrawTake) {
  plugin::Registry registry;
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
  SceneSpec spec = base_spec();
  spec.modes.push_back(ModeSpec{"follow", plugin("position_following", {}, at(9)), 0u});
  BuildError error;
  std::optional<BuiltScene> built = build_scene(spec, registry, nullptr, &error);
  ASSERT_TRUE(built) << error.message;
  ASSERT_TRUE(built->devices->activate(&error)) << error.message;
  auto second = SceneGeneration::build(spec, registry, *built->devices, load_models(spec, &error),
                                       nullptr, &error);
  ASSERT_TRUE(second) << error.message;

  TeleopScene& a = built->generation->scene();
  TeleopScene& b = second->scene();
  SceneSwitch sw(a, 1);
  uint64_t k = 0;
  auto tick = [&] {
    const TickContext ctx{k, 0.001 * static_cast<double>(k), 0.001};
    ++k;
    sw.read(ctx);
    sw.evaluate(ctx);
    sw.write(ctx);
  };
  sw.on_start();
  tick();
  EXPECT_EQ(sw.running(), 1u);

  ASSERT_TRUE(sw.offer(b, 2));
  EXPECT_FALSE(sw.offer(b, 3)) << "an offer is pending";
  EXPECT_TRUE(sw.withdraw());
  EXPECT_FALSE(sw.withdraw()) << "nothing left to withdraw";
  tick();
  EXPECT_EQ(sw.running(), 1u) << "a withdrawn offer is never taken";
  EXPECT_EQ(&sw.current(), &a);

  ASSERT_TRUE(sw.offer(b, 2));
  tick();
  EXPECT_EQ(sw.running(), 2u);
  EXPECT_EQ(sw.swaps(), 1u);
  EXPECT_EQ(&sw.current(), &b);
  EXPECT_FALSE(sw.withdraw()) << "taken: the haptic thread has it";
  EXPECT_EQ(a.stats().ticks, 2u);
  EXPECT_EQ(b.stats().ticks, 1u);
  // The new scene started from the old one's state: no read error, and its
  // mode entered at the swap.
  EXPECT_EQ(b.stats().master_read_errors, 0u);
  EXPECT_EQ(b.stats().mode_entries, 1u);
  // Settled: the next offer is accepted.
  EXPECT_TRUE(sw.offer(a, 3));
  EXPECT_TRUE(sw.withdraw());
}

}  // namespace
}  // namespace vfix::scenetest
