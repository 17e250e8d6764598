// The slave's mid-level controller (Section 2.1, Fig. 3): resolved rates,
// admittance with a PI force loop, the hybrid projection, limits, hold on
// corrupt input, and no allocation on the haptic thread.
#include "control/slave_controller.hpp"

#include "control/pd_motion_loop.hpp"
#include "core/rt_guard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace vfix::control {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDt = 1e-3;  // the MLC at 1 kHz

SlaveControllerParams base_params() {
  SlaveControllerParams p = SlaveControllerParams::scalar_rr(10.0);
  p.admittance_gain = 0.01;  // m/(N*s)
  p.velocity_limit = 0.01;   // m/s
  p.force_limit = 2.0;       // N
  return p;
}

SlaveMeasurement at(const Vec3& p, const Vec3& f = Vec3::Zero()) { return {p, f}; }

TEST(ControlSlave, ResolvedRatesPerAxisGainAndFeedForward) {
  SlaveControllerParams params = base_params();
  params.k_rr = Vec3(1, 2, 3);
  SlaveController c(params);
  c.reset(Vec3::Zero());
  const auto out = c.update(SlaveSetpoint::motion(Vec3(1e-3, 1e-3, 1e-3), Vec3(1e-4, 0, 0)),
                            at(Vec3::Zero()), kDt);
  EXPECT_EQ(out.flags, 0u);
  EXPECT_LE((out.v_cmd_WT_W - Vec3(1.1e-3, 2e-3, 3e-3)).norm(), 1e-15);
  EXPECT_LE((out.p_cmd_WT - kDt * Vec3(1.1e-3, 2e-3, 3e-3)).norm(), 1e-18);
  EXPECT_EQ(out.rank, 0);
  // servo_cp ignores force entirely, and v_m stays whole.
  const auto pushed = c.update(SlaveSetpoint::motion(Vec3::Zero()), at(Vec3::Zero(), Vec3(0, 0, 1.5)), kDt);
  EXPECT_LE(pushed.v_cmd_WT_W.norm(), 1e-15);
}

TEST(ControlSlave, AdmittanceSignConvention) {
  // n_d = -z (probe pressing down onto a surface), f_des = 0.7 N; the
  // surface pushes back up with 0.5 N, so the probe applies 0.5 N along n_d:
  // error 0.2 N, v = K_a * 0.2 * n_d = 2 mm/s downward.
  SlaveController c(base_params());
  c.reset(Vec3::Zero());
  const auto out = c.update(SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -1), 0.7),
                            at(Vec3::Zero(), Vec3(0, 0, 0.5)), kDt);
  EXPECT_EQ(out.rank, 1);
  EXPECT_NEAR(out.v_cmd_WT_W.z(), -0.01 * 0.2, 1e-15);
  EXPECT_NEAR(out.e_f_W.z(), -0.2, 1e-15);  // error vector: 0.2 N along n_d
  EXPECT_LE((out.f_cmd_W - Vec3(0, 0, -0.7)).norm(), 1e-15);
  // The per-command gain overrides the default.
  const auto out2 = c.update(
      SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -1), 0.7, 0.02),
      at(Vec3::Zero(), Vec3(0, 0, 0.5)), kDt);
  EXPECT_NEAR(out2.v_cmd_WT_W.z(), -0.02 * 0.2, 1e-15);
}

TEST(ControlSlave, MotionAcrossNdIsUnaffectedByForceError) {
  // n_d = z; x_des off in x, y and z. Whatever the force error, the x, y
  // velocity is exactly the resolved rates' and the z velocity exactly the
  // admittance's: the position error along n_d is ignored.
  const Vec3 n_d = Vec3(1, 1, 1).normalized();
  SlaveControllerParams params = base_params();
  params.velocity_limit = 1.0;  // out of the way here
  params.force_limit = 100.0;
  const Vec3 p_des(2e-3, -1e-3, 3e-3);
  const Vec3 v_m = 10.0 * p_des;
  const Mat3 omega = n_d * n_d.transpose();
  for (const double f_meas : {-5.0, -0.7, 0.0, 0.3, 4.0}) {
    SlaveController c(params);
    c.reset(Vec3::Zero());
    const Vec3 f_meas_W = f_meas * Vec3(0.3, -0.2, 1.0);  // with a lateral part too
    const auto out = c.update(SlaveSetpoint::admittance(p_des, Vec3::Zero(), n_d, 0.7),
                              at(Vec3::Zero(), f_meas_W), kDt);
    const Vec3 motion_part = (Mat3::Identity() - omega) * out.v_cmd_WT_W;
    EXPECT_LE((motion_part - (Mat3::Identity() - omega) * v_m).norm(), 1e-15) << f_meas;
    const double along = n_d.dot(out.v_cmd_WT_W);
    EXPECT_NEAR(along, 0.01 * (0.7 + f_meas_W.dot(n_d)), 1e-15) << f_meas;
  }
}

TEST(ControlSlave, ZeroNdIsPureMotion) {
  // The ABI's n_d is "unit or 0": 0 means no force-controlled direction.
  SlaveController c(base_params());
  c.reset(Vec3::Zero());
  const auto out = c.update(SlaveSetpoint::admittance(Vec3(0, 0, 1e-4), Vec3::Zero(), Vec3::Zero(), 0.7),
                            at(Vec3::Zero(), Vec3(0, 0, 0.5)), kDt);
  EXPECT_EQ(out.rank, 0);
  EXPECT_EQ(out.flags, 0u);
  EXPECT_LE((out.v_cmd_WT_W - Vec3(0, 0, 1e-3)).norm(), 1e-15);
  EXPECT_EQ(out.f_cmd_W, Vec3::Zero());
}

TEST(ControlSlave, TwoForceDirectionsLeaveOneMotionDirection) {
  SlaveControllerParams params = base_params();
  params.velocity_limit = 1.0;
  SlaveController c(params);
  c.reset(Vec3::Zero());
  SlaveSetpoint sp;
  sp.mode = SlaveMode::kAdmittance;
  sp.p_des_WT = Vec3(1e-3, 1e-3, 1e-3);
  sp.force_dirs_W = {Vec3::UnitX(), Vec3(1, 0, 1), Vec3::Zero()};  // span{x, z}
  sp.force_dir_count = 2;
  sp.f_des_W = Vec3(0.5, 7.0, 0.0);  // its y part is outside range(N): ignored
  const auto out = c.update(sp, at(Vec3::Zero()), kDt);
  EXPECT_EQ(out.rank, 2);
  EXPECT_LE((out.f_cmd_W - Vec3(0.5, 0, 0)).norm(), 1e-15);
  EXPECT_LE((out.v_cmd_WT_W - Vec3(0.01 * 0.5, 10.0 * 1e-3, 0.0)).norm(), 1e-15);
}

// A point mass (the stage) under the PD LLC, against a spring floor at
// z = 0 (contact stiffness k): closed loop at 1 kHz, plant substeps of 0.1 ms.
struct ContactRun {
  double final_error = 0;   // |f - f_des| at the end
  double settle_time = -1;  // s, after which |f - f_des| < 0.01 N for good
  double max_force = 0;     // N, over the whole run
  double max_integral = 0;  // N*s
};

// The floor may recede at floor_speed (m/s, downward): a moving surface.
ContactRun run_contact(SlaveController& c, double f_des, double seconds, double z0 = 0.5e-3,
                       double k = 1000.0, double floor_speed = 0.0) {
  const double mass = 0.5, damping = 2.0;  // kg, N*s/m
  const PdMotionLoop llc(PdGains::uniform(2000.0, 60.0, 20.0));
  Vec3 p(0, 0, z0), v = Vec3::Zero();
  c.reset(p);
  const Vec3 n_d(0, 0, -1);  // press down
  ContactRun run;
  const int ticks = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < ticks; ++i) {
    const double t = i * kDt;
    const auto f_env = [&](const Vec3& q, double tq) {
      return Vec3(0, 0, k * std::max(0.0, -floor_speed * tq - q.z()));
    };
    const Vec3 f_meas = f_env(p, t);
    const double f_applied = -f_meas.dot(n_d);
    const double err = std::abs(f_applied - f_des);
    if (err >= 0.01) run.settle_time = -1;
    else if (run.settle_time < 0) run.settle_time = i * kDt;
    run.max_force = std::max(run.max_force, f_applied);
    run.final_error = err;
    const auto out = c.update(SlaveSetpoint::admittance(Vec3(0, 0, z0), Vec3::Zero(), n_d, f_des),
                              at(p, f_meas), kDt);
    run.max_integral = std::max(run.max_integral, c.force_integral_W().norm());
    for (int s = 0; s < 10; ++s) {
      const double h = kDt / 10;
      const Vec3 f = llc.force(out.p_cmd_WT, out.v_cmd_WT_W, p, v) + f_env(p, t + s * h) - damping * v;
      v += h / mass * f;
      p += h * v;
    }
  }
  return run;
}

SlaveControllerParams pi_params() {
  SlaveControllerParams p = base_params();
  // k * K_a = 20 1/s. A PI on a position-servoed (integrating) plant must
  // overshoot: in static contact v = 0 needs the integral back at zero, so
  // the error must change sign. The overshoot is about K_i times the
  // integral gathered in the rise; K_i << k K_a^2 / 4 keeps it small.
  p.admittance_gain = 0.02;
  p.force_integral_gain = 0.002;  // m/(N*s^2)
  p.force_integral_limit = 0.5;   // N*s
  p.velocity_limit = 0.005;       // m/s
  return p;
}

TEST(ControlSlave, PiForceLoopRegulatesContactForce) {
  SlaveController c(pi_params());
  const ContactRun run = run_contact(c, 0.7, 3.0);
  std::printf("settle %.3f s, max force %.4f N, final error %.2e N, max integral %.3e N*s\n",
              run.settle_time, run.max_force, run.final_error, run.max_integral);
  EXPECT_GE(run.settle_time, 0.0);
  EXPECT_LT(run.settle_time, 2.0);
  EXPECT_LT(run.final_error, 0.01);
  // Stated bound: overshoot at most 1 % of the setpoint (0.007 N).
  EXPECT_LT(run.max_force, 0.7 * 1.01);
}

TEST(ControlSlave, IntegralRemovesTheErrorOnARecedingSurface) {
  // The floor moves away at 0.5 mm/s. P alone needs an error v/K_a =
  // 0.025 N to follow it; the integral brings it to zero. This is what the
  // I of the PI is for. With the small K_i that bounds the overshoot the
  // integral is slow (zero at K_i/K_a = 0.1 1/s): 30 s of contact.
  SlaveControllerParams p_only = pi_params();
  p_only.force_integral_gain = 0.0;
  SlaveController c_p(p_only), c_pi(pi_params());
  const ContactRun run_p = run_contact(c_p, 0.7, 30.0, 0.5e-3, 1000.0, 0.5e-3);
  const ContactRun run_pi = run_contact(c_pi, 0.7, 30.0, 0.5e-3, 1000.0, 0.5e-3);
  std::printf("receding floor: final error P %.4f N, PI %.2e N\n", run_p.final_error,
              run_pi.final_error);
  EXPECT_NEAR(run_p.final_error, 0.5e-3 / 0.02, 1e-3);
  EXPECT_LT(run_pi.final_error, 0.005);
}

TEST(ControlSlave, SaturatedVelocityDoesNotWindTheIntegratorUp) {
  // In free space the force error stays 0.7 N and the velocity sits at its
  // limit: conditional integration keeps the integral at zero, so the
  // contact that follows does not overshoot more than from rest.
  SlaveController c(pi_params());
  c.reset(Vec3::Zero());
  SlaveControlOutput out;
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < 2000; ++i) {
    out = c.update(SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -1), 0.7),
                   at(p), kDt);
    p = out.p_cmd_WT;  // an ideal stage: free fall at the commanded speed
    ASSERT_TRUE(out.flags & kVelocityLimited);
    ASSERT_TRUE(out.flags & kIntegratorFrozen);
  }
  EXPECT_EQ(c.force_integral_W().norm(), 0.0);
  EXPECT_NEAR(out.v_cmd_WT_W.z(), -0.005, 1e-15);
  // A long approach (5 mm in free space at the limit) then contact: same
  // bound as from 0.5 mm.
  SlaveController c2(pi_params());
  const ContactRun run = run_contact(c2, 0.7, 4.0, 5e-3);
  EXPECT_LT(run.max_force, 0.7 * 1.01);
  EXPECT_LT(run.final_error, 0.01);
}

TEST(ControlSlave, IntegralClampBoundsTheIntegral) {
  SlaveControllerParams params = pi_params();
  params.velocity_limit = 10.0;  // never saturates: only the clamp bounds it
  params.force_integral_limit = 0.05;
  SlaveController c(params);
  c.reset(Vec3::Zero());
  SlaveControlOutput out;
  for (int i = 0; i < 1000; ++i) {
    out = c.update(SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -1), 0.7),
                   at(Vec3::Zero()), kDt);
  }
  EXPECT_TRUE(out.flags & kIntegratorClamped);
  EXPECT_NEAR(c.force_integral_W().norm(), 0.05, 1e-15);
  // Turning n_d drops the integral's part across the new direction.
  out = c.update(SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(1, 0, 0), 0.0),
                 at(Vec3::Zero()), kDt);
  EXPECT_LE(std::abs(c.force_integral_W().z()), 1e-15);
  EXPECT_LE(std::abs(out.v_cmd_WT_W.z()), 1e-15);
}

TEST(ControlSlave, VelocityLimitHoldsAndKeepsDirection) {
  SlaveController c(base_params());
  c.reset(Vec3::Zero());
  const Vec3 far(0.3, -0.4, 0.0);  // resolved rates ask for 5 m/s
  const auto out = c.update(SlaveSetpoint::motion(far), at(Vec3::Zero()), kDt);
  EXPECT_TRUE(out.flags & kVelocityLimited);
  EXPECT_NEAR(out.v_cmd_WT_W.norm(), 0.01, 1e-15);
  EXPECT_LE((out.v_cmd_WT_W.normalized() - far.normalized()).norm(), 1e-12);
  // Hybrid: the sum is limited, not each part.
  const auto hybrid = c.update(SlaveSetpoint::admittance(far, Vec3::Zero(), Vec3(0, 0, -1), 2.0),
                               at(Vec3::Zero()), kDt);
  EXPECT_LE(hybrid.v_cmd_WT_W.norm(), 0.01 * (1 + 1e-12));
}

TEST(ControlSlave, ForceLimitScalesTheCommandAndRefusesToPushHarder) {
  SlaveController c(base_params());  // f_max = 2 N
  c.reset(Vec3::Zero());
  // The command asks for 10 N: it is scaled to 2 N.
  auto out = c.update(SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -1), 10.0),
                      at(Vec3::Zero(), Vec3(0, 0, 1.0)), kDt);
  EXPECT_TRUE(out.flags & kForceLimited);
  EXPECT_NEAR(out.f_cmd_W.norm(), 2.0, 1e-15);
  EXPECT_NEAR(out.e_f_W.z(), -1.0, 1e-15);  // 2 N wanted, 1 N applied
  // Closed loop with the huge command: the contact force ends at f_max.
  SlaveControllerParams params = pi_params();
  params.force_limit = 2.0;
  SlaveController c2(params);
  const ContactRun run = run_contact(c2, 10.0, 3.0);
  EXPECT_LT(run.max_force, 2.0 * 1.01);
  // Position following (servo_cp) into tissue: once the probe applies more
  // than f_max, motion further along the applied force is removed; sideways
  // and away stay allowed.
  const Vec3 f_meas(0, 0, 3.0);  // the tissue pushes up with 3 N: the probe pushes down
  out = c.update(SlaveSetpoint::motion(Vec3(1e-4, 0, -1e-3)), at(Vec3::Zero(), f_meas), kDt);
  EXPECT_TRUE(out.flags & kOverForce);
  EXPECT_LE(std::abs(out.v_cmd_WT_W.z()), 1e-15);
  EXPECT_NEAR(out.v_cmd_WT_W.x(), 1e-3, 1e-15);
  out = c.update(SlaveSetpoint::motion(Vec3(0, 0, 1e-3)), at(Vec3::Zero(), f_meas), kDt);
  EXPECT_NEAR(out.v_cmd_WT_W.z(), 1e-2, 1e-15);  // retreat allowed
}

TEST(ControlSlave, FollowingErrorIsBounded) {
  // A blocked stage (never moves): p_cmd stops max_following_error ahead.
  SlaveController c(base_params());
  c.reset(Vec3::Zero());
  SlaveControlOutput out;
  for (int i = 0; i < 2000; ++i) out = c.update(SlaveSetpoint::motion(Vec3(0.1, 0, 0)), at(Vec3::Zero()), kDt);
  EXPECT_TRUE(out.flags & kFollowingClamped);
  EXPECT_NEAR(out.p_cmd_WT.x(), 0.005, 1e-15);
}

void expect_hold(const SlaveControlOutput& out, const Vec3& p_cmd_before) {
  EXPECT_TRUE(out.flags & kHeld);
  EXPECT_EQ(out.v_cmd_WT_W, Vec3::Zero());
  EXPECT_EQ(out.p_cmd_WT, p_cmd_before);
  EXPECT_TRUE(out.f_cmd_W.allFinite());
  EXPECT_TRUE(out.e_f_W.allFinite());
}

TEST(ControlSlave, NonFiniteInputGivesHoldNeverNan) {
  SlaveController c(pi_params());
  c.reset(Vec3(0, 0, 1e-3));
  const SlaveSetpoint good =
      SlaveSetpoint::admittance(Vec3(1e-3, 0, 0), Vec3::Zero(), Vec3(0, 0, -1), 0.7);
  const SlaveMeasurement m = at(Vec3(0, 0, 1e-3), Vec3(0, 0, 0.2));
  c.update(good, m, kDt);  // p_cmd moves once
  const Vec3 p_cmd = c.p_cmd_WT();
  const Vec3 integral = c.force_integral_W();
  for (const double bad : {kNan, kInf, -kInf}) {
    for (int field = 0; field < 4; ++field) {
      SlaveSetpoint sp = good;
      sp.p_des_WT[field % 3] = bad;
      if (field == 3) sp.v_des_WT_W.x() = bad;
      expect_hold(c.update(sp, m, kDt), p_cmd);
    }
    SlaveSetpoint sp = good;
    sp.f_des_W.z() = bad;
    expect_hold(c.update(sp, m, kDt), p_cmd);
    sp = good;
    sp.force_dirs_W[0].y() = bad;  // a corrupt n_d is a hold, not pure motion
    expect_hold(c.update(sp, m, kDt), p_cmd);
    expect_hold(c.update(SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(bad, 0, 0), 0.7), m, kDt),
                p_cmd);
    expect_hold(c.update(SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -1), bad), m, kDt),
                p_cmd);
    sp = good;
    sp.admittance_gain = bad;
    expect_hold(c.update(sp, m, kDt), p_cmd);
    expect_hold(c.update(good, at(Vec3(bad, 0, 0)), kDt), p_cmd);
    expect_hold(c.update(good, at(m.p_WT, Vec3(0, bad, 0)), kDt), p_cmd);
    expect_hold(c.update(good, m, bad), p_cmd);
  }
  expect_hold(c.update(good, m, 0.0), p_cmd);
  expect_hold(c.update(good, m, -kDt), p_cmd);
  SlaveSetpoint bad_count = good;
  bad_count.force_dir_count = 4;
  expect_hold(c.update(bad_count, m, kDt), p_cmd);
  EXPECT_EQ(c.force_integral_W(), integral);  // a hold integrates nothing
  // Finite but overflowing: |p_des| near the double range.
  expect_hold(c.update(SlaveSetpoint::motion(Vec3(1e308, 0, 0)), m, kDt), p_cmd);
  // Huge but representable: limited to v_max along the right direction.
  const auto huge = c.update(SlaveSetpoint::motion(Vec3(1e300, 1e300, 0)), m, kDt);
  EXPECT_TRUE(huge.flags & kVelocityLimited);
  EXPECT_NEAR(huge.v_cmd_WT_W.x(), pi_params().velocity_limit / std::sqrt(2.0), 1e-15);
  c.reset(m.p_WT);
  c.update(good, m, kDt);
  const Vec3 p_cmd2 = c.p_cmd_WT();
  expect_hold(c.update(good, m, kNan), p_cmd2);
  // Unprimed controller, non-finite first sample: hold at zero, then the
  // first finite sample primes it.
  SlaveController fresh(pi_params());
  expect_hold(fresh.update(good, at(Vec3(kNan, 0, 0)), kDt), Vec3::Zero());
  EXPECT_FALSE(fresh.primed());
  const auto ok = fresh.update(SlaveSetpoint::motion(Vec3(0, 0, 1)), at(Vec3(0, 0, 1)), kDt);
  EXPECT_TRUE(fresh.primed());
  EXPECT_EQ(ok.p_cmd_WT, Vec3(0, 0, 1));
  // Mode kHold: zero velocity, not flagged as corrupt.
  const auto held = fresh.update(SlaveSetpoint{}, at(Vec3(0, 0, 1)), kDt);
  EXPECT_EQ(held.flags, kHeld);
}

TEST(ControlSlave, BadParametersThrowOnTheMainThread) {
  auto with = [](auto f) {
    SlaveControllerParams p;
    f(p);
    return p;
  };
  EXPECT_NO_THROW(SlaveController{});
  EXPECT_THROW(SlaveController(with([](auto& p) { p.k_rr.x() = -1; })), std::invalid_argument);
  EXPECT_THROW(SlaveController(with([](auto& p) { p.admittance_gain = kNan; })), std::invalid_argument);
  EXPECT_THROW(SlaveController(with([](auto& p) { p.force_integral_gain = -1; })), std::invalid_argument);
  EXPECT_THROW(SlaveController(with([](auto& p) { p.force_integral_limit = kInf; })), std::invalid_argument);
  EXPECT_THROW(SlaveController(with([](auto& p) { p.velocity_limit = 0; })), std::invalid_argument);
  EXPECT_THROW(SlaveController(with([](auto& p) { p.force_limit = -2; })), std::invalid_argument);
  EXPECT_THROW(SlaveController(with([](auto& p) { p.max_following_error = 0; })), std::invalid_argument);
}

TEST(ControlSlave, PdMotionLoopForceAndSaturation) {
  const PdMotionLoop llc(PdGains{Vec3(100, 200, 300), Vec3(1, 2, 3), 10.0});
  const Vec3 f = llc.force(Vec3(0.01, 0.01, 0.01), Vec3(0.1, 0, 0), Vec3::Zero(), Vec3(0, 0.1, 0));
  EXPECT_LE((f - Vec3(1.0 + 0.1, 2.0 - 0.2, 3.0)).norm(), 1e-14);
  EXPECT_FALSE(llc.saturated());
  const Vec3 big = llc.force(Vec3(1, 1, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  EXPECT_TRUE(llc.saturated());
  EXPECT_NEAR(big.norm(), 10.0, 1e-12);
  EXPECT_LE((big.normalized() - Vec3(100, 200, 0).normalized()).norm(), 1e-12);
  EXPECT_EQ(llc.force(Vec3(kNan, 0, 0), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()), Vec3::Zero());
  EXPECT_EQ(PdMotionLoop(PdGains::uniform(100, 1, 0)).force(Vec3::Ones(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()),
            Vec3::Zero());
}

TEST(ControlSlave, UpdateAllocatesNothing) {
  SlaveController c(pi_params());
  c.reset(Vec3::Zero());
  const PdMotionLoop llc(PdGains::uniform(2000, 60, 20));
  SlaveSetpoint general;
  general.mode = SlaveMode::kAdmittance;
  general.force_dirs_W = {Vec3::UnitX(), Vec3(1, 1, 0), Vec3(2, 2, 0)};
  general.force_dir_count = 3;
  general.f_des_W = Vec3(0.3, 0.2, 0.1);
  ASSERT_TRUE(rt::available());
  rt::reset();
  double sum = 0;
  {
    rt::ScopedArm arm;
    for (int i = 0; i < 1000; ++i) {
      const Vec3 p(0, 0, -1e-6 * i);
      const auto a = c.update(SlaveSetpoint::admittance(Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -1), 0.7),
                              at(p, Vec3(0, 0, 1e-3 * i)), kDt);
      const auto b = c.update(general, at(p), kDt);
      const auto h = c.update(general, at(Vec3(kNan, 0, 0)), kDt);
      sum += a.v_cmd_WT_W.z() + b.v_cmd_WT_W.x() + h.v_cmd_WT_W.x() +
             llc.force(a.p_cmd_WT, a.v_cmd_WT_W, p, Vec3::Zero()).z();
    }
  }
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(rt::counts().allocations, 0u);
  if (rt::features().locks) {
    EXPECT_EQ(rt::counts().locks, 0u);
  }
  if (rt::features().throws) {
    EXPECT_EQ(rt::counts().throws, 0u);
  }
}

}  // namespace
}  // namespace vfix::control
