// The blend of a mode switch: a C1 ramp for the master's force, and the new
// mode's slave command with its target and force setpoint ramped.
#include "scene/mode_blend.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace vfix::scene {
namespace {

vfix_device_command command(uint32_t mode) {
  vfix_device_command c{};
  c.struct_size = sizeof c;
  c.mode = mode;
  return c;
}

TEST(RampWeight, IsASmoothstepFromZeroToOne) {
  EXPECT_EQ(ramp_weight(-1), 0.0);
  EXPECT_EQ(ramp_weight(0), 0.0);
  EXPECT_EQ(ramp_weight(0.5), 0.5);
  EXPECT_EQ(ramp_weight(1), 1.0);
  EXPECT_EQ(ramp_weight(7), 1.0);
  EXPECT_EQ(ramp_weight(std::numeric_limits<double>::quiet_NaN()), 1.0);
  // Monotone, with zero slope at both ends: the force's rate does not jump.
  double last = 0;
  for (int i = 1; i <= 1000; ++i) {
    const double w = ramp_weight(i / 1000.0);
    ASSERT_GE(w, last);
    last = w;
  }
  EXPECT_LT(ramp_weight(1e-3) / 1e-3, 1e-2);
  EXPECT_LT((1 - ramp_weight(1 - 1e-3)) / 1e-3, 1e-2);
  // The largest per-tick step of a 0.5 s ramp at 1 kHz is 1.5 / 500.
  double step = 0;
  for (int i = 1; i <= 500; ++i) step = std::max(step, ramp_weight(i / 500.0) - ramp_weight((i - 1) / 500.0));
  EXPECT_LE(step, 1.5 / 500 + 1e-12);
}

TEST(BlendSlave, MotionTargetRampsFromTheOldTarget) {
  vfix_device_command from = command(VFIX_CMD_SERVO_CP), to = command(VFIX_CMD_SERVO_CP), out{};
  store(Vec3(0, 0, 0.01), from.p_des_WT);
  store(Vec3(0.02, 0, 0.01), to.p_des_WT);
  store(Vec3(0.01, 0, 0), to.v_des_WT_W);
  SlaveAtSwitch at;
  at.p_WT = Vec3(5, 5, 5);  // unused: the old mode had a target
  blend_slave_command(from, to, at, 0.25, out);
  EXPECT_EQ(out.mode, VFIX_CMD_SERVO_CP);
  EXPECT_LT((as_vec3(out.p_des_WT) - Vec3(0.005, 0, 0.01)).norm(), 1e-15);
  EXPECT_LT((as_vec3(out.v_des_WT_W) - Vec3(0.0025, 0, 0)).norm(), 1e-15);
  blend_slave_command(from, to, at, 1.0, out);
  EXPECT_LT((as_vec3(out.p_des_WT) - as_vec3(to.p_des_WT)).norm(), 0.0 + 1e-18);
}

TEST(BlendSlave, FromAHoldTheTargetStartsAtTheSlave) {
  vfix_device_command from = command(VFIX_CMD_NONE), to = command(VFIX_CMD_SERVO_CP), out{};
  store(Vec3(0.02, 0, 0), to.p_des_WT);
  SlaveAtSwitch at;
  at.p_WT = Vec3(0, 0.01, 0);
  blend_slave_command(from, to, at, 0.0, out);
  EXPECT_LT((as_vec3(out.p_des_WT) - at.p_WT).norm(), 1e-15);
  blend_slave_command(from, to, at, 0.5, out);
  EXPECT_LT((as_vec3(out.p_des_WT) - Vec3(0.01, 0.005, 0)).norm(), 1e-15);
}

TEST(BlendSlave, ForceSetpointRampsFromTheAppliedForce) {
  vfix_device_command from = command(VFIX_CMD_SERVO_CP), to = command(VFIX_CMD_ADMITTANCE), out{};
  store(Vec3(0, 0, -1), to.n_d_W);
  to.f_des = 0.7;
  to.admittance_gain = 0.002;
  SlaveAtSwitch at;
  at.f_applied_W = Vec3(0.1, 0, -1.5);  // 1.5 N into the surface along n_d
  blend_slave_command(from, to, at, 0.0, out);
  EXPECT_EQ(out.mode, VFIX_CMD_ADMITTANCE);
  EXPECT_NEAR(out.f_des, 1.5, 1e-15);
  blend_slave_command(from, to, at, 0.5, out);
  EXPECT_NEAR(out.f_des, 1.1, 1e-15);
  EXPECT_EQ(out.admittance_gain, 0.002);
  // A probe pulling away applies no force along n_d: the ramp starts at 0.
  at.f_applied_W = Vec3(0, 0, 2);
  blend_slave_command(from, to, at, 0.0, out);
  EXPECT_EQ(out.f_des, 0.0);
}

TEST(BlendSlave, BetweenAdmittanceModesTheSetpointsBlend) {
  vfix_device_command from = command(VFIX_CMD_ADMITTANCE), to = command(VFIX_CMD_ADMITTANCE), out{};
  from.f_des = 0.4;
  to.f_des = 1.0;
  store(Vec3(0, 0, -1), to.n_d_W);
  blend_slave_command(from, to, SlaveAtSwitch{}, 0.5, out);
  EXPECT_NEAR(out.f_des, 0.7, 1e-15);
}

TEST(BlendSlave, AHoldIsTakenAtOnce) {
  vfix_device_command from = command(VFIX_CMD_ADMITTANCE), to = command(VFIX_CMD_NONE), out{};
  blend_slave_command(from, to, SlaveAtSwitch{}, 0.1, out);
  EXPECT_EQ(out.mode, VFIX_CMD_NONE);
}

TEST(SlaveCommandFinite, ChecksTheFieldsItsModeUses) {
  vfix_device_command c = command(VFIX_CMD_SERVO_CP);
  EXPECT_TRUE(slave_command_finite(c));
  c.f_des = std::nan("");  // not used by servo_cp
  EXPECT_TRUE(slave_command_finite(c));
  c.mode = VFIX_CMD_ADMITTANCE;
  EXPECT_FALSE(slave_command_finite(c));
  c.f_des = 0;
  c.n_d_W[1] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(slave_command_finite(c));
  c.mode = 77;
  EXPECT_FALSE(slave_command_finite(c));
  EXPECT_TRUE(slave_command_finite(command(VFIX_CMD_NONE)));
}

}  // namespace
}  // namespace vfix::scene
