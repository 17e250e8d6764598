// sim_master through the C ABI, in closed loop with Algorithm 1 and the
// wall fixture: (a) hold, (b) press into a wall.
#include "hand_response.hpp"
#include "plugin_harness.hpp"
#include "teleop_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vfix::simtest {
namespace {

constexpr double kRate = 1000.0;  // Hz

ArmConstants constants(const Values& v) {
  return ArmConstants{v.value("mass").number, v.value("damping").number,
                      v.value("hand_stiffness").number, v.value("hand_damping").number};
}

Vec3 p_of(const vfix_device_state& s) { return as_vec3(s.p_WT); }
Vec3 f_of(const vfix_device_state& s) { return as_vec3(s.f_T_W); }

// ---------------------------------------------------------------------------
// (a) hold
// ---------------------------------------------------------------------------

TEST(SimMasterHold, SettlesOnAMovedHoldPointWithinTheTremorBound) {
  Library lib(sim_master_path());
  const Vec3 c0(0.01, -0.02, 0.03), c1(0.03, -0.02, 0.025);
  Values v(lib.descriptor());
  v.set("trajectory", std::string("hold")).set("centre", c0);
  Device master(lib, v);
  master.start();
  const ArmConstants arm = constants(v);
  const double rms = v.value("tremor_amplitude").number;
  const double hz = v.value("tremor_frequency").number;

  run_master_loop(master, nullptr, kRate, 0, ticks(1.0, kRate), [](const TickSample&) {});
  ASSERT_EQ(master.set_param("centre", c1), 0);
  run_master_loop(master, nullptr, kRate, ticks(1.0, kRate), ticks(3.0, kRate),
                  [](const TickSample&) {});

  // From t = 3 s the step of |c1 - c0| has decayed by exp(-sigma * 2 s)
  // (sigma = 11/s with the defaults: e^-22), leaving the tremor, whose
  // per-axis peak is at most the sum of its lines through H(j w).
  const double transient = 2.0 * (c1 - c0).norm() * std::exp(-decay_rate(arm) * 2.0);
  const double axis_peak = tremor_peak_bound(arm, rms, hz);
  const double bound = std::sqrt(3.0) * axis_peak * 1.01 + transient;
  double max_err = 0.0;
  Vec3 sum_sq = Vec3::Zero();
  long n = 0;
  run_master_loop(master, nullptr, kRate, ticks(3.0, kRate), ticks(5.0, kRate),
                  [&](const TickSample& s) {
                    const Vec3 e = p_of(s.state) - c1;
                    max_err = std::max(max_err, e.norm());
                    sum_sq += e.cwiseProduct(e);
                    ++n;
                  });
  EXPECT_LT(max_err, bound);
  record("max_error_m", max_err);
  record("bound_m", bound);
  // The bound is not vacuous: the tremor is there, at the RMS that H
  // predicts. The lines (8.5, 9.5, 10.5, 11.5 Hz) differ by whole hertz,
  // so over 2 s their cross terms cancel and the RMS is exact up to the
  // integrator's error.
  const double expected_rms = tremor_rms(arm, rms, hz);
  record("expected_rms_m", expected_rms);
  record("rms_x_m", std::sqrt(sum_sq[0] / static_cast<double>(n)));
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(std::sqrt(sum_sq[a] / static_cast<double>(n)), expected_rms, 0.02 * expected_rms)
        << "axis " << a;
  }
}

TEST(SimMasterHold, WithoutTremorTheHoldErrorIsZero) {
  Library lib(sim_master_path());
  const Vec3 c(0.0, 0.05, -0.01);
  Values v(lib.descriptor());
  v.set("centre", c).set("tremor_amplitude", 0.0);
  Device master(lib, v);
  master.start();
  double max_err = 0.0;
  run_master_loop(master, nullptr, kRate, 0, ticks(2.0, kRate), [&](const TickSample& s) {
    max_err = std::max(max_err, (p_of(s.state) - c).norm());
  });
  EXPECT_LT(max_err, 1e-12);
}

TEST(SimMasterHold, ConstantForceOffsetsTheHandleByForceOverHandStiffness) {
  Library lib(sim_master_path());
  const Vec3 c(0.01, 0.0, 0.0), f_T_W(0.6, -0.3, 0.15);
  Values v(lib.descriptor());
  v.set("centre", c).set("tremor_amplitude", 0.0);
  Device master(lib, v);
  master.start();
  const ArmConstants arm = constants(v);
  vfix_device_state s = blank_state();
  for (long k = 0; k < ticks(3.0, kRate); ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(master.read(t, s), VFIX_RW_OK);
    ASSERT_EQ(master.write(t, servo_cf(f_T_W)), VFIX_RW_OK);
  }
  // Static balance: the hand's spring carries the commanded force, so the
  // handle moves along f (a frame or sign slip would move it elsewhere)
  // and the hand feels -f (measured_cf is the hand's force on the handle).
  const Vec3 expected = c + f_T_W / arm.hand_stiffness;
  EXPECT_LT((p_of(s) - expected).norm(), 1e-9) << p_of(s).transpose();
  EXPECT_LT((f_of(s) + f_T_W).norm(), 1e-7) << f_of(s).transpose();
  EXPECT_LT(as_vec3(s.v_WT_W).norm(), 1e-9);
}

TEST(SimMasterHold, CommandedForceIsSaturatedToMaxForce) {
  Library lib(sim_master_path());
  Values v(lib.descriptor());
  v.set("tremor_amplitude", 0.0).set("max_force", 2.0);
  Device master(lib, v);
  master.start();
  EXPECT_DOUBLE_EQ(master.info().max_force, 2.0);
  vfix_device_state s = blank_state();
  for (long k = 0; k < ticks(3.0, kRate); ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(master.read(t, s), VFIX_RW_OK);
    ASSERT_EQ(master.write(t, servo_cf(Vec3(0, 0, 30.0))), VFIX_RW_OK);
  }
  EXPECT_NEAR(s.f_T_W[2], -2.0, 1e-7);
}

TEST(SimMasterScript, ReactionDelayShiftsTheWholeResponseInTime) {
  // The arm's dynamics do not depend on time, so an operator who reacts
  // 0.2 s later produces the same motion 0.2 s later (tremor off: it is
  // the hand's own, not delayed). 0.2 s is a whole number of substeps, so
  // the two runs integrate the same steps and agree to round-off.
  auto run = [](double delay) {
    Library lib(sim_master_path());
    Values v(lib.descriptor());
    v.set("trajectory", std::string("line")).set("delay", delay).set("tremor_amplitude", 0.0)
        .set("period", 1.5);
    Device master(lib, v);
    master.start();
    std::vector<Vec3> p;
    run_master_loop(master, nullptr, kRate, 0, ticks(3.0, kRate),
                    [&](const TickSample& s) { p.push_back(p_of(s.state)); });
    return p;
  };
  const std::vector<Vec3> early = run(0.1), late = run(0.3);
  const long shift = ticks(0.2, kRate);
  double max_diff = 0.0, travel = 0.0;
  for (size_t k = static_cast<size_t>(shift); k < late.size(); ++k) {
    max_diff = std::max(max_diff, (late[k] - early[k - static_cast<size_t>(shift)]).norm());
    travel = std::max(travel, (early[k] - early[0]).norm());
  }
  EXPECT_LT(max_diff, 1e-12);
  EXPECT_GT(travel, 0.039);  // it went from point_a to point_b (4 cm)
  // Before its reaction the hand waits: the late arm has not moved at 0.3 s.
  EXPECT_LT((late[static_cast<size_t>(ticks(0.3, kRate))] - late[0]).norm(), 1e-15);
}

// ---------------------------------------------------------------------------
// (b) press into the wall
// ---------------------------------------------------------------------------

struct PressRun {
  std::vector<double> t, z, vz, fz;  // handle z, its velocity, hand force z
  double max_render = 0.0;
  bool saturated = false;
};

PressRun press(double tremor, double rate, double wall_k, double wall_b, double seconds) {
  Library mlib(sim_master_path()), wlib(wall_path());
  Values mv(mlib.descriptor());
  mv.set("trajectory", std::string("press")).set("tremor_amplitude", tremor);
  Values wv(wlib.descriptor());
  wv.set("point", Vec3::Zero()).set("normal", Vec3::UnitZ()).set("stiffness", wall_k)
      .set("damping", wall_b);
  Device master(mlib, mv);
  Fixture wall(wlib, wv);
  master.start();
  PressRun r;
  run_master_loop(master, &wall, rate, 0, ticks(seconds, rate), [&](const TickSample& s) {
    r.t.push_back(s.t);
    r.z.push_back(s.state.p_WT[2]);
    r.vz.push_back(s.state.v_WT_W[2]);
    r.fz.push_back(s.state.f_T_W[2]);
    r.max_render = std::max(r.max_render, s.render.f_T_W.norm());
    r.saturated = r.saturated || s.render.saturated;
  });
  return r;
}

TEST(SimMasterPress, WithoutTremorPenetrationIsHandForceOverWallStiffness) {
  Library lib(sim_master_path());
  Values mv(lib.descriptor());
  const ArmConstants arm = constants(mv);
  const double K = 500.0, b = 2.0;
  const double depth = mv.value("depth").number;
  const PressRun r = press(0.0, kRate, K, b, 10.0);
  ASSERT_FALSE(r.saturated);
  // The target reaches -depth at t = period + delay = 4.15 s; by 8 s the z
  // mode (stiffness k_h + K, damping b_h + b + wall b) has decayed by
  // exp(-15/s * 3.85 s) ~ 1e-25. The circle runs in x-y and the wall is
  // frictionless, so nothing else drives z.
  const double settle = std::exp(-decay_rate(arm, K, b) * 3.85);
  ASSERT_LT(settle, 1e-20);
  const double expected_pen = arm.hand_stiffness * depth / (arm.hand_stiffness + K);
  record("expected_penetration_m", expected_pen);
  record("final_penetration_m", -r.z.back());
  record("final_hand_push_N", -r.fz.back());
  for (size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] < 8.0) continue;
    const double pen = -r.z[i];
    const double hand_push = -r.fz[i];  // the hand pushes down: f_z < 0
    // Static: K pen = hand force; 1e-9 N covers round-off of ~1e4 steps.
    EXPECT_NEAR(K * pen, hand_push, 1e-9) << "t = " << r.t[i];
    EXPECT_NEAR(pen, expected_pen, 1e-12) << "t = " << r.t[i];
  }
}

TEST(SimMasterPress, WithTremorMeanPenetrationIsMeanHandForceOverWallStiffness) {
  Library lib(sim_master_path());
  Values mv(lib.descriptor());
  const double K = 500.0, b = 2.0, T = 1.0 / kRate;
  const double m = 0.25, b_arm = 0.5;  // the defaults, asserted below
  const PressRun r = press(5e-5, kRate, K, b, 12.0);
  ASSERT_FALSE(r.saturated);

  // Over [ta, tb] the continuous z equation integrates to
  //   m (vz_b - vz_a) = int f_hand dt + T sum_k f_wall,k - b_arm (z_b - z_a),
  // f_wall,k = K pen_k - b vz_k held over each tick (zero-order hold). So
  //   K mean(pen) - mean(-f_hand) = b mean(vz)
  //       + (int f_hand dt / W - mean(f_hand)) + (m dvz + b_arm dz) / W,
  // with |mean(vz)| <= |dz| / W + T/2 max|az| and the rectangle rule's
  // error <= T/2 max|df_hand/dt|. The tolerance is that bound, doubled
  // because the maxima are estimated from samples.
  size_t a = 0;
  while (r.t[a] < 6.0) ++a;
  const size_t e = r.t.size() - 1;
  double sum_pen = 0.0, sum_push = 0.0, max_df = 0.0, max_az = 0.0;
  for (size_t i = a; i < e; ++i) {
    sum_pen += -r.z[i];
    sum_push += -r.fz[i];
    max_df = std::max(max_df, std::abs(r.fz[i + 1] - r.fz[i]) / T);
    max_az = std::max(max_az, std::abs(r.vz[i + 1] - r.vz[i]) / T);
    ASSERT_GT(-r.z[i], 0.0) << "left the wall at t = " << r.t[i];
  }
  const double n = static_cast<double>(e - a);
  const double W = n * T;
  const double dz = std::abs(r.z[e] - r.z[a]), dvz = std::abs(r.vz[e] - r.vz[a]);
  const double tol =
      2.0 * (b * (dz / W + 0.5 * T * max_az) + 0.5 * T * max_df + (m * dvz + b_arm * dz) / W);
  const double mean_pen = sum_pen / n, mean_push = sum_push / n;
  EXPECT_NEAR(K * mean_pen, mean_push, tol);
  record("K_mean_penetration_N", K * mean_pen);
  record("mean_hand_push_N", mean_push);
  record("tolerance_N", tol);
  // The tolerance must be far below the force itself, or the check says
  // nothing: a 1 % error in the wall's stiffness has to show.
  EXPECT_LT(tol, 0.005 * mean_push);
  EXPECT_EQ(mv.value("mass").number, m);
  EXPECT_EQ(mv.value("damping").number, b_arm);
}

}  // namespace
}  // namespace vfix::simtest
