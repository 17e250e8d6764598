// The simulation models on their own (linked from the static library),
// against closed-form physics.
#include "sim/cartesian_stage.hpp"
#include "sim/force_sensor.hpp"
#include "sim/hand.hpp"
#include "sim/master_arm.hpp"
#include "sim/plane_contact.hpp"
#include "sim/rng.hpp"
#include "sim/slave_mlc.hpp"
#include "sim/substeps.hpp"
#include "sim/trajectory.hpp"
#include "sim/tremor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace vfix::simdev {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Random numbers
// ---------------------------------------------------------------------------

TEST(Rng, SameSeedSameStreamOtherSeedOtherStream) {
  Rng a(5), b(5), c(6);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, SeedZeroIsUsable) {
  Rng r(0);
  uint64_t acc = 0;
  for (int i = 0; i < 8; ++i) acc |= r.next_u64();
  EXPECT_NE(acc, 0u);
}

TEST(Rng, UniformAndGaussianMoments) {
  Rng r(11);
  const int n = 200000;
  double su = 0, sg = 0, sg2 = 0, sg4 = 0, umin = 1;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform_open0();
    umin = std::min(umin, u);
    su += u;
    const double g = r.gaussian();
    sg += g;
    sg2 += g * g;
    sg4 += g * g * g * g;
  }
  EXPECT_GT(umin, 0.0);
  // 5 standard errors: uniform mean 1/2 (sd 0.289), normal moments 0, 1, 3.
  EXPECT_NEAR(su / n, 0.5, 5 * 0.2887 / std::sqrt(n));
  EXPECT_NEAR(sg / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sg2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sg4 / n, 3.0, 5 * std::sqrt(96.0 / n));
}

// ---------------------------------------------------------------------------
// Substeps
// ---------------------------------------------------------------------------

TEST(Substeps, CoverTheIntervalWithStepsOfAtMostATenthOfAMillisecond) {
  struct Case {
    double interval;
    int count;
  } cases[] = {{1e-3, 10}, {1e-2, 100}, {5e-5, 1}, {1.5e-4, 2}, {1.0 / 3000.0, 4}};
  for (const Case& c : cases) {
    const SubstepPlan p = plan_substeps(c.interval);
    EXPECT_EQ(p.count, c.count) << c.interval;
    EXPECT_NEAR(p.count * p.dt, c.interval, 1e-18);
    EXPECT_LE(p.dt, kMaxSubstep * (1 + 1e-12));
    EXPECT_EQ(p.skipped, 0.0);
  }
}

TEST(Substeps, LongGapsAreBoundedAndNothingIsNothing) {
  const SubstepPlan p = plan_substeps(2.0);
  EXPECT_EQ(p.count, 1000);
  EXPECT_NEAR(p.skipped, 1.9, 1e-12);
  for (double bad : {0.0, -1e-3, kNaN, kInf}) {
    EXPECT_EQ(plan_substeps(bad).count, 0) << bad;
  }
}

// ---------------------------------------------------------------------------
// Trajectories and tremor
// ---------------------------------------------------------------------------

TrajectorySpec spec(TrajectoryKind k) {
  TrajectorySpec s;
  s.kind = k;
  s.centre = Vec3(0.01, 0.02, 0.03);
  s.point_a = Vec3(-0.02, 0, 0.01);
  s.point_b = Vec3(0.02, 0.01, 0.0);
  s.radius = 0.02;
  s.period = 2.0;
  s.depth = 0.005;
  return s;
}

TEST(Trajectory, NamesParse) {
  TrajectoryKind k{};
  EXPECT_TRUE(parse_trajectory("press", k));
  EXPECT_EQ(k, TrajectoryKind::kPress);
  EXPECT_FALSE(parse_trajectory("Press", k));
  EXPECT_FALSE(parse_trajectory("", k));
}

TEST(Trajectory, VelocityIsTheDerivativeOfPosition) {
  for (TrajectoryKind k : {TrajectoryKind::kHold, TrajectoryKind::kLine, TrajectoryKind::kCircle,
                           TrajectoryKind::kPress}) {
    const TrajectorySpec s = spec(k);
    for (double tau = 0.01; tau < 5.0; tau += 0.137) {
      const double h = 1e-6;
      const Vec3 fd = (target_at(s, tau + h).p_W - target_at(s, tau - h).p_W) / (2 * h);
      EXPECT_LT((fd - target_at(s, tau).v_W).norm(), 1e-7) << int(k) << " tau " << tau;
    }
  }
}

TEST(Trajectory, ShapesAsSpecified) {
  const TrajectorySpec line = spec(TrajectoryKind::kLine);
  EXPECT_LT((target_at(line, 0.0).p_W - line.point_a).norm(), 1e-15);
  EXPECT_LT((target_at(line, 1.0).p_W - line.point_b).norm(), 1e-15);
  EXPECT_LT(target_at(line, 1.0).v_W.norm(), 1e-15);  // turning point
  EXPECT_LT((target_at(line, 2.0).p_W - line.point_a).norm(), 1e-15);

  const TrajectorySpec circle = spec(TrajectoryKind::kCircle);
  for (double tau = 0.0; tau < 4.0; tau += 0.31) {
    const Vec3 d = target_at(circle, tau).p_W - circle.centre;
    EXPECT_NEAR(d.head<2>().norm(), 0.02, 1e-15);
    EXPECT_EQ(d.z(), 0.0);
  }
  const TrajectorySpec press = spec(TrajectoryKind::kPress);
  EXPECT_NEAR(target_at(press, 0.0).p_W.z(), 0.03, 1e-15);
  for (double tau = 2.0; tau < 6.0; tau += 0.29) {
    const TargetSample s = target_at(press, tau);
    EXPECT_NEAR(s.p_W.z(), 0.03 - 0.005, 1e-15);
    EXPECT_EQ(s.v_W.z(), 0.0);
    EXPECT_NEAR((s.p_W - press.centre).head<2>().norm(), 0.02, 1e-15);
  }
}

TEST(Trajectory, BeforeTheStartTheTargetWaitsAtRest) {
  const TrajectorySpec c = spec(TrajectoryKind::kCircle);
  const TargetSample s = target_at(c, -0.5);
  EXPECT_LT((s.p_W - target_at(c, 0.0).p_W).norm(), 1e-15);
  EXPECT_EQ(s.v_W.norm(), 0.0);
}

TEST(Tremor, RmsPerAxisAsAskedAndVelocityConsistent) {
  const Tremor tr(3);
  const double rms = 5e-5, hz = 10.0;
  Vec3 ss = Vec3::Zero();
  const int n = 20000;  // 2 s at 10 kHz: whole periods of every beat
  for (int i = 0; i < n; ++i) {
    Vec3 d, v;
    tr.evaluate(i * 1e-4, rms, hz, d, v);
    ss += d.cwiseProduct(d);
  }
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::sqrt(ss[a] / n), rms, 1e-3 * rms);
  Vec3 d1, v1, d2, v2, d, v;
  const double h = 1e-7, t = 0.4321;
  tr.evaluate(t + h, rms, hz, d1, v1);
  tr.evaluate(t - h, rms, hz, d2, v2);
  tr.evaluate(t, rms, hz, d, v);
  EXPECT_LT(((d1 - d2) / (2 * h) - v).norm(), 1e-7);
  tr.evaluate(t, 0.0, hz, d, v);
  EXPECT_EQ(d.norm() + v.norm(), 0.0);
}

TEST(Tremor, AxesAreNotCopiesOfEachOther) {
  const Tremor tr(3);
  Vec3 d, v;
  tr.evaluate(0.123, 1e-4, 10.0, d, v);
  EXPECT_NE(d.x(), d.y());
  EXPECT_NE(d.y(), d.z());
}

TEST(Hand, TracksTheDelayedTargetPlusUndelayedTremor) {
  HandParams p;
  p.trajectory = spec(TrajectoryKind::kCircle);
  p.delay = 0.2;
  p.tremor_rms = 3e-5;
  p.tremor_frequency = 9.0;
  const Hand hand(9);
  const Tremor tremor(9);
  for (double tau : {0.1, 0.7, 2.3}) {
    Vec3 d, v;
    tremor.evaluate(tau, p.tremor_rms, p.tremor_frequency, d, v);
    const TargetSample expected = target_at(p.trajectory, tau - 0.2);
    const TargetSample got = hand.pose_at(p, tau);
    EXPECT_LT((got.p_W - (expected.p_W + d)).norm(), 1e-15);
    EXPECT_LT((got.v_W - (expected.v_W + v)).norm(), 1e-15);
  }
}

// ---------------------------------------------------------------------------
// Master arm
// ---------------------------------------------------------------------------

MasterArmParams free_arm(double mass, double damping) {
  MasterArmParams p;
  p.mass = mass;
  p.damping = damping;
  p.max_force = 100.0;
  p.hand.trajectory.kind = TrajectoryKind::kHold;
  return p;  // hand stiffness and damping 0: the hand has let go
}

TEST(MasterArm, ConstantForceAcceleratesAsNewtonSays) {
  MasterArm arm(1);
  const MasterArmParams p = free_arm(0.5, 0.0);
  arm.start(p);
  const Vec3 f(1.0, -2.0, 0.5);
  // In 1 ms reads: one call integrates at most kMaxAdvance.
  for (int k = 1; k <= 1000; ++k) arm.advance_to(k * 1e-3, f, p);
  // Semi-implicit Euler: x_n = a dt^2 n (n + 1) / 2, i.e. a t^2/2 (1 + dt/t).
  const Vec3 a = f / 0.5;
  EXPECT_LT((arm.p_WT() - 0.5 * a * (1.0 + 1e-4)).norm(), 1e-9);
  EXPECT_LT((arm.v_WT_W() - a).norm(), 1e-9);
}

TEST(MasterArm, ViscousDampingDecaysAtCOverM) {
  MasterArm arm(1);
  const MasterArmParams p = free_arm(0.25, 0.5);
  arm.start(p);
  for (int k = 1; k <= 200; ++k) arm.advance_to(k * 1e-3, Vec3(0.5, 0, 0), p);  // get going
  const double v0 = arm.v_WT_W().x();
  for (int k = 201; k <= 1200; ++k) arm.advance_to(k * 1e-3, Vec3::Zero(), p);
  // Implicit Euler of v' = -(c/m) v: (1 + dt c/m)^-n, within 1e-4 of exp.
  EXPECT_NEAR(arm.v_WT_W().x() / v0, std::exp(-2.0), 1e-4);
}

TEST(MasterArm, UndampedHandSpringOscillatesWithoutDriftingEnergy) {
  MasterArm arm(1);
  MasterArmParams p = free_arm(0.25, 0.0);
  p.hand.stiffness = 400.0;
  arm.start(p);
  arm.advance_to(0.05, Vec3(2.0, 0, 0), p);  // pluck
  auto energy = [&] {
    return 0.5 * p.mass * arm.v_WT_W().squaredNorm() + 0.5 * 400.0 * arm.p_WT().squaredNorm();
  };
  const double e0 = energy();
  double lo = e0, hi = e0;
  for (int i = 1; i <= 1000; ++i) {
    arm.advance_to(0.05 + i * 0.01, Vec3::Zero(), p);
    lo = std::min(lo, energy());
    hi = std::max(hi, energy());
  }
  // Symplectic: the energy oscillates by O(omega dt) = 0.4 %, never drifts.
  EXPECT_LT((hi - lo) / e0, 0.01);
}

TEST(MasterArm, DeliveredForceIsSaturatedInNormAndNaNIsZero) {
  EXPECT_LT((MasterArm::delivered_force(Vec3(3, 4, 0), 2.0) - Vec3(1.2, 1.6, 0)).norm(), 1e-15);
  EXPECT_EQ(MasterArm::delivered_force(Vec3(kNaN, 0, 0), 2.0).norm(), 0.0);
  EXPECT_EQ(MasterArm::delivered_force(Vec3(1, 0, 0), 0.0).norm(), 0.0);
  EXPECT_EQ(MasterArm::delivered_force(Vec3(1, 0, 0), 2.0), Vec3(1, 0, 0));
}

// ---------------------------------------------------------------------------
// Slave pieces
// ---------------------------------------------------------------------------

TEST(PlaneContact, PenaltyAlongTheNormalOnlyWhenInsideAndNeverPulling) {
  PlaneEnvironment env;
  env.point_W = Vec3(0, 0, 0.1);
  env.normal_W = Vec3(0, 0, 2);  // normalised inside
  env.stiffness = 1000;
  env.damping = 10;
  const double r = 0.005;
  EXPECT_EQ(ball_plane_contact(env, r, Vec3(0, 0, 0.106), Vec3(0, 0, -1)).f_W.norm(), 0.0);
  ContactState c = ball_plane_contact(env, r, Vec3(1, 2, 0.103), Vec3(0.5, 0, -0.01));
  EXPECT_NEAR(c.penetration, 0.002, 1e-15);
  EXPECT_LT((c.f_W - Vec3(0, 0, 1000 * 0.002 + 10 * 0.01)).norm(), 1e-12);
  // Leaving at 1 m/s: the damper would pull (2 - 10 < 0); the surface does not.
  c = ball_plane_contact(env, r, Vec3(0, 0, 0.103), Vec3(0, 0, 1.0));
  EXPECT_EQ(c.f_W.norm(), 0.0);
  EXPECT_GT(c.penetration, 0.0);
  env.normal_W = Vec3::Zero();
  EXPECT_EQ(ball_plane_contact(env, r, Vec3(0, 0, 0), Vec3::Zero()).f_W.norm(), 0.0);
}

TEST(ForceSensor, ReadingIsTruthPlusBiasPlusHeldNoise) {
  ForceSensor s(4);
  const Vec3 f(1, 2, 3), b(0.1, 0.2, 0.3);
  EXPECT_EQ(s.reading(f, b), f + b);  // nothing drawn yet
  s.draw(0.0);
  EXPECT_EQ(s.reading(f, b), f + b);
  s.draw(0.5);
  const Vec3 r1 = s.reading(f, b);
  EXPECT_EQ(s.reading(f, b), r1);  // held until the next draw
  EXPECT_NE(r1, f + b);
}

TEST(SlaveMlc, ResolvedRatesFeedForwardAndLimit) {
  MlcGains g{10.0, 0.05};
  SlaveCommand c;
  EXPECT_EQ(mlc_velocity(c, Vec3(1, 2, 3), Vec3::Zero(), g).norm(), 0.0);  // stop
  c.mode = SlaveMode::kServoCp;
  c.p_des_W = Vec3(0.001, 0, 0);
  c.v_ff_W = Vec3(0, 0.002, 0);
  EXPECT_LT((mlc_velocity(c, Vec3::Zero(), Vec3::Zero(), g) - Vec3(0.01, 0.002, 0)).norm(), 1e-15);
  c.p_des_W = Vec3(0.3, 0.4, 0);
  c.v_ff_W.setZero();
  // 5 m/s asked, 0.05 allowed, direction kept.
  EXPECT_LT((mlc_velocity(c, Vec3::Zero(), Vec3::Zero(), g) - Vec3(0.03, 0.04, 0)).norm(), 1e-15);
}

TEST(SlaveMlc, AdmittanceMovesAlongNdByTheForceErrorAndTracksAcrossIt) {
  MlcGains g{10.0, 1.0};
  SlaveCommand c;
  c.mode = SlaveMode::kAdmittance;
  c.p_des_W = Vec3(0.01, 0, 0.5);  // its z is across nothing: projected away
  c.n_d_W = Vec3(0, 0, -1);
  c.f_des = 2.0;
  c.admittance_gain = 0.01;
  // Reading 0.5 N up (the surface pushes back 0.5 N): the probe applies
  // 0.5 N along n_d, 1.5 N short, so it moves along n_d at 0.015 m/s.
  const Vec3 v = mlc_velocity(c, Vec3::Zero(), Vec3(0, 0, 0.5), g);
  EXPECT_LT((v - Vec3(0.1, 0, -0.015)).norm(), 1e-15) << v.transpose();
  // Pushing 3 N: back off.
  EXPECT_GT(mlc_velocity(c, Vec3::Zero(), Vec3(0, 0, 3.0), g).z(), 0.0);
}

TEST(CartesianStage, PdSettlesOnTheReferenceAndCoastsWithMotorsOff) {
  StageParams p{2.0, 20.0, 3e4, 350.0, 20.0};
  CartesianStage st;
  st.reset(Vec3::Zero());
  for (int i = 0; i < 5000; ++i) st.step(1e-4, Vec3(0.01, 0, 0), Vec3::Zero(), true, p);
  // Constant velocity: the PD lags by the friction it must overcome, c v / kp,
  // less the v dt the stage moves after the force is computed.
  EXPECT_NEAR(st.v_WT_W().x(), 0.01, 1e-9);
  EXPECT_NEAR(st.p_ref_W().x() - st.p_WT().x(), 20.0 * 0.01 / 3e4 - 0.01 * 1e-4, 1e-12);
  for (int i = 0; i < 10000; ++i) st.step(1e-4, Vec3(0.01, 0, 0), Vec3::Zero(), false, p);
  // Motors off: friction alone, v = v0 exp(-c t / m) -> e^-10 after 1 s.
  EXPECT_NEAR(st.v_WT_W().x(), 0.01 * std::exp(-10.0), 1e-7);
  EXPECT_EQ(st.motor_force_W().norm(), 0.0);
  EXPECT_EQ(st.p_ref_W(), st.p_WT());
}

TEST(CartesianStage, BlockedStageDoesNotWindUp) {
  StageParams p{2.0, 20.0, 3e4, 350.0, 20.0};
  CartesianStage st;
  st.reset(Vec3::Zero());
  // An external 1 MN/m spring at x = 0 holds it while the command pushes on.
  for (int i = 0; i < 20000; ++i) {
    const Vec3 f_ext(-1e6 * std::max(0.0, st.p_WT().x()), 0, 0);
    st.step(1e-4, Vec3(0.05, 0, 0), f_ext, true, p);
  }
  EXPECT_LE(st.p_ref_W().x() - st.p_WT().x(), 20.0 / 3e4 + 1e-12);
  EXPECT_NEAR(st.motor_force_W().norm(), 20.0, 1e-9);
}

}  // namespace
}  // namespace vfix::simdev
