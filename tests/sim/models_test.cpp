// The simulation models on their own (linked from engine/sim's static
// library), against closed-form physics.
#include "sim/cartesian_stage.hpp"
#include "sim/force_sensor.hpp"
#include "sim/hand.hpp"
#include "sim/master_arm.hpp"
#include "sim/rng.hpp"
#include "sim/slave_model.hpp"
#include "sim/surface_contact.hpp"
#include "sim/substeps.hpp"
#include "sim/trajectory.hpp"
#include "sim/tremor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace vfix::sim {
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

// The closest point of a horizontal surface at z = 0.1 under the probe.
sdk::SurfacePoint floor_below(const Vec3& c, double stiffness) {
  sdk::SurfacePoint sp;
  sp.p_W = Vec3(c.x(), c.y(), 0.1);
  sp.n_W = Vec3::UnitZ();
  sp.signed_distance = c.z() - 0.1;
  sp.stiffness = stiffness;
  sp.triangle = 7;
  return sp;
}

TEST(PenaltyContact, AlongTheNormalOnlyWhenInsideAndNeverPulling) {
  ContactParams p{1000.0, 10.0, 0.005};
  Vec3 c(0, 0, 0.106);  // 1 mm clear
  EXPECT_FALSE(penalty_contact(floor_below(c, kNaN), c, Vec3(0, 0, -1), p).touching);
  c = Vec3(1, 2, 0.103);  // 2 mm deep, moving in at 1 cm/s and sideways
  ContactState s = penalty_contact(floor_below(c, kNaN), c, Vec3(0.5, 0, -0.01), p);
  EXPECT_TRUE(s.touching);
  EXPECT_NEAR(s.depth, 0.002, 1e-15);
  EXPECT_EQ(s.stiffness, 1000.0);  // no annotation: the default
  EXPECT_EQ(s.triangle, 7u);
  // Frictionless: the sideways 0.5 m/s gives no sideways force.
  EXPECT_LT((s.f_W - Vec3(0, 0, 1000 * 0.002 + 10 * 0.01)).norm(), 1e-12);
  // Leaving at 1 m/s: the damper would pull (2 - 10 < 0); the surface does not.
  s = penalty_contact(floor_below(c, kNaN), c, Vec3(0, 0, 1.0), p);
  EXPECT_EQ(s.f_W.norm(), 0.0);
  EXPECT_GT(s.depth, 0.0);
}

TEST(PenaltyContact, TheTrianglesAnnotationIsTheStiffness) {
  const ContactParams p{1000.0, 0.0, 0.005};
  const Vec3 c(0, 0, 0.104);  // 1 mm deep, at rest
  const ContactState soft = penalty_contact(floor_below(c, 300.0), c, Vec3::Zero(), p);
  const ContactState hard = penalty_contact(floor_below(c, 1500.0), c, Vec3::Zero(), p);
  EXPECT_NEAR(soft.f_W.z(), 0.3, 1e-12);
  EXPECT_NEAR(hard.f_W.z(), 1.5, 1e-12);
  EXPECT_EQ(hard.stiffness, 1500.0);
  // Deeper than the radius (the centre inside the material): still pushed out.
  const Vec3 deep(0, 0, 0.099);
  const ContactState in = penalty_contact(floor_below(deep, kNaN), deep, Vec3::Zero(), p);
  EXPECT_NEAR(in.depth, 0.006, 1e-15);
  EXPECT_GT(in.f_W.z(), 0.0);
  EXPECT_NEAR(in.n_W.z(), 1.0, 1e-12);
}

TEST(SurfaceContact, NoModelIsFreeSpace) {
  SurfaceContact none;
  EXPECT_FALSE(none.has_environment());
  const ContactState s = none.evaluate(Vec3::Zero(), Vec3::Zero(), ContactParams{1e4, 10, 0.01});
  EXPECT_FALSE(s.touching);
  EXPECT_EQ(s.f_W, Vec3::Zero());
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

TEST(CartesianStage, ForceAcceleratesAndFrictionDecaysAtCOverM) {
  const StageParams p{2.0, 20.0};
  CartesianStage st;
  st.reset(Vec3::Zero());
  // 1 N for 1 ms from rest: v = F t / m (friction changes it by c t / m = 1 %).
  for (int i = 0; i < 10; ++i) st.step(1e-4, Vec3(1, 0, 0), Vec3::Zero(), p);
  EXPECT_NEAR(st.v_WT_W().x(), 1e-3 / 2.0, 1e-3 / 2.0 * 0.011);
  const double v0 = st.v_WT_W().x();
  // Coasting 1 s: v = v0 exp(-c t / m) = v0 e^-10 (implicit Euler, 1e4 steps).
  for (int i = 0; i < 10000; ++i) st.step(1e-4, Vec3::Zero(), Vec3::Zero(), p);
  EXPECT_NEAR(st.v_WT_W().x() / v0, std::exp(-10.0), 5e-6);
  // A NaN force is not integrated.
  const Vec3 before = st.p_WT();
  st.step(1e-4, Vec3(kNaN, 0, 0), Vec3::Zero(), p);
  EXPECT_EQ(st.p_WT(), before);
}

SlaveModelParams free_params() {
  SlaveModelParams p;
  p.stage = StageParams{2.0, 20.0};
  p.llc = control::PdGains::uniform(3e4, 350.0, 20.0);
  return p;
}

TEST(SlaveModel, MidLevelOncePerTickLowLevelEverySubstep) {
  SlaveModel m(1, control::SlaveControllerParams::scalar_rr(20.0), SurfaceContact{});
  const SlaveModelParams p = free_params();
  m.start(Vec3::Zero());
  // 0.4 mm away: 8 mm/s, inside the default 10 mm/s velocity limit.
  const auto sp = control::SlaveSetpoint::motion(Vec3(0.0004, 0, 0));
  // A second command in the same tick does nothing: one MLC step per tick.
  m.advance_to(1e-3, true, p);
  m.sample_sensor(p);
  ASSERT_TRUE(m.command(1e-3, sp));
  const Vec3 p_cmd = m.last_output().p_cmd_WT;
  EXPECT_NEAR(p_cmd.x(), 1e-3 * 20.0 * 0.0004, 1e-15);  // dt K_rr (x_des - x)
  EXPECT_FALSE(m.command(1e-3, sp));
  EXPECT_EQ(m.last_output().p_cmd_WT, p_cmd);
  // The reference runs from where it was to p_cmd over one period, then stays.
  Vec3 v;
  EXPECT_NEAR(m.reference_at(1.5e-3, &v).x(), 0.5 * p_cmd.x(), 1e-15);
  EXPECT_NEAR(v.x(), p_cmd.x() / 1e-3, 1e-12);
  EXPECT_EQ(m.reference_at(5e-3, &v), p_cmd);
  EXPECT_EQ(v, Vec3::Zero());
  // 2 s of ticks: the stage settles on x_des.
  for (int k = 2; k <= 2000; ++k) {
    const double t = k * 1e-3;
    m.advance_to(t, true, p);
    m.sample_sensor(p);
    m.command(t, sp);
  }
  EXPECT_NEAR(m.stage().p_WT().x(), 0.0004, 1e-8);
  EXPECT_EQ(m.measured_force_W(), Vec3::Zero());  // no environment, no noise
}

TEST(SlaveModel, AfterCoastingTheRearmIsBumpless) {
  SlaveModel m(1, control::SlaveControllerParams::scalar_rr(20.0), SurfaceContact{});
  const SlaveModelParams p = free_params();
  m.start(Vec3::Zero());
  const auto hold = control::SlaveSetpoint{};
  // Pushed off at 10 mm/s with the motors off: it coasts away.
  m.advance_to(1e-3, true, p);
  m.command(1e-3, control::SlaveSetpoint::motion(Vec3(0.05, 0, 0)));
  for (int k = 2; k <= 100; ++k) m.advance_to(k * 1e-3, true, p);
  m.advance_to(0.2, false, p);
  EXPECT_TRUE(m.needs_rearm());
  const Vec3 where = m.stage().p_WT();
  m.rearm(0.199);
  EXPECT_FALSE(m.needs_rearm());
  EXPECT_EQ(m.controller().p_cmd_WT(), where);
  // Holding from there: no jump back to the old target.
  for (int k = 200; k <= 400; ++k) {
    const double t = k * 1e-3;
    m.advance_to(t, true, p);
    m.sample_sensor(p);
    m.command(t, hold);
  }
  EXPECT_LT((m.stage().p_WT() - where).norm(), 1e-4);
}

}  // namespace
}  // namespace vfix::sim
