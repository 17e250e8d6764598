// What the scene sends a master that renders impedances itself
// (VFIX_CMD_SERVO_CI, ABI 1.4): the elements and the force together, with
// VFIX_CI_EXACT only when the elements alone make that force.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "loop/tick.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "scene/teleop_scene.hpp"

#include <vfix/frames.hpp>

namespace vfix::scenetest {
namespace {

using plugin::DeviceInstance;
using plugin::FixtureInstance;
using plugin::ParamSet;

class ServoCiCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_.scan_directory(std::string(VFIX_TEST_PLUGIN_BUILD_DIR) + "/good");
  }

  // The test device's tool sits at the origin, 1 cm under walls at
  // z = 1 cm: 500 N/m of wall gives 5 N upwards.
  void build(bool servo_ci, std::vector<double> stiffnesses, double max_force = 10) {
    const plugin::PluginEntry* dev = registry_.find(VFIX_KIND_DEVICE, "test_device");
    const plugin::PluginEntry* wall = registry_.find(VFIX_KIND_FIXTURE, "test_wall");
    ASSERT_NE(dev, nullptr);
    ASSERT_NE(wall, nullptr);
    ParamSet dp(*dev->desc);
    std::string error;
    ASSERT_TRUE(dp.set_bool("servo_ci", servo_ci, &error)) << error;
    ASSERT_TRUE(dp.set("max_force", max_force, &error)) << error;
    master_ = DeviceInstance::create(*dev, dp, host_, &error);
    ASSERT_TRUE(master_) << error;
    for (double k : stiffnesses) {
      ParamSet wp(*wall->desc);
      ASSERT_TRUE(wp.set("height", 0.01, &error)) << error;
      ASSERT_TRUE(wp.set("stiffness", k, &error)) << error;
      walls_.push_back(*FixtureInstance::create(*wall, wp, host_, &error));
    }
    ASSERT_TRUE(master_->configure(&error)) << error;
    ASSERT_TRUE(master_->activate(&error)) << error;
    std::vector<FixtureInstance*> f;
    for (FixtureInstance& w : walls_) f.push_back(&w);
    scene_.emplace(*master_, nullptr, f, SceneOptions{});
    scene_->on_start();
    TickContext ctx{0, 0.001, 0.001};
    scene_->read(ctx);
    scene_->evaluate(ctx);
  }

  const vfix_device_command& cmd() const { return scene_->master_command(); }

  static plugin::Registry registry_;
  plugin::Host host_;
  std::optional<DeviceInstance> master_;
  std::vector<FixtureInstance> walls_;
  std::optional<TeleopScene> scene_;
};
plugin::Registry ServoCiCommand::registry_;

TEST_F(ServoCiCommand, AForceOnlyMasterGetsServoCf) {
  build(false, {500});
  EXPECT_EQ(cmd().mode, VFIX_CMD_SERVO_CF);
  EXPECT_NEAR(cmd().f_T_W[2], 5.0, 1e-9);
  EXPECT_EQ(cmd().ci_count, 0u);
}

TEST_F(ServoCiCommand, OneElementIsExactAndCarriesItsForce) {
  build(true, {500});
  ASSERT_EQ(cmd().mode, VFIX_CMD_SERVO_CI);
  ASSERT_EQ(cmd().ci_count, 1u);
  EXPECT_EQ(cmd().ci_flags & VFIX_CI_EXACT, VFIX_CI_EXACT);
  EXPECT_NEAR(cmd().f_T_W[2], 5.0, 1e-9);
  // The element is the wall's: its spring, its frame at the wall.
  EXPECT_DOUBLE_EQ(cmd().ci[0].p_WC[2], 0.01);
  EXPECT_DOUBLE_EQ(cmd().ci[0].k_neg[2], 500.0);
  scene_->write(TickContext{0, 0.001, 0.001});
  EXPECT_EQ(scene_->stats().master_write_errors, 0u) << "the device takes servo_ci";
}

TEST_F(ServoCiCommand, TwoElementsAreSentBothWithTheirSum) {
  build(true, {200, 300});
  ASSERT_EQ(cmd().mode, VFIX_CMD_SERVO_CI);
  EXPECT_EQ(cmd().ci_count, 2u);
  EXPECT_EQ(cmd().ci_flags & VFIX_CI_EXACT, VFIX_CI_EXACT);
  EXPECT_NEAR(cmd().f_T_W[2], 5.0, 1e-9);
}

TEST_F(ServoCiCommand, ASaturatedForceIsNotExact) {
  build(true, {5000}, 10);  // 50 N asked, 10 N allowed
  ASSERT_EQ(cmd().mode, VFIX_CMD_SERVO_CI);
  EXPECT_EQ(cmd().ci_count, 1u);
  EXPECT_EQ(cmd().ci_flags & VFIX_CI_EXACT, 0u) << "the element alone would push 50 N";
  EXPECT_NEAR(as_vec3(cmd().f_T_W).norm(), 10.0, 1e-9);
}

TEST_F(ServoCiCommand, MoreElementsThanTheCommandHoldsAreNotExact) {
  build(true, std::vector<double>(VFIX_MAX_CI_ELEMENTS + 1, 100.0));
  ASSERT_EQ(cmd().mode, VFIX_CMD_SERVO_CI);
  EXPECT_EQ(cmd().ci_count, VFIX_MAX_CI_ELEMENTS);
  EXPECT_EQ(cmd().ci_flags & VFIX_CI_EXACT, 0u);
  EXPECT_NEAR(cmd().f_T_W[2], 5.0, 1e-9);
}

}  // namespace
}  // namespace vfix::scenetest
