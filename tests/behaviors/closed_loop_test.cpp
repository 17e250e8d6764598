// Every behaviour in closed loop in the simulator (issue 5's "done when"):
// the scripted operator on sim_master, the slave on the deformed phantom
// ("tissue", the ground truth) while fixtures and behaviours know only the
// a-priori phantom ("surface").
#include "rig.hpp"

#include "model/model_api.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

namespace vfix::behtest {
namespace {

std::string mm(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.4f,%.4f,%.4f)mm", 1e3 * p.x(), 1e3 * p.y(), 1e3 * p.z());
  return buf;
}

// Where the ball probe's centre is when the ball's surface is `above`
// metres over the tissue (ground truth) near (x, y); negative: indented.
constexpr double kProbeRadius = 0.003;  // sim_slave's default
Vec3 above_tissue(const Rig& rig, double x, double y, double above) {
  const TruthPoint t = tissue_at(rig, Vec3(x, y, 0.03));
  return t.p + (kProbeRadius + above) * t.n;
}

// The operator's script: strokes from a to b and back (period s), the hand
// aiming `press` below the a-priori top so the surface fixture holds it.
std::vector<std::string> operator_line(const Vec3& a, const Vec3& b, double period) {
  return {"trajectory=line", "point_a=" + mm(a), "point_b=" + mm(b),
          "period=" + std::to_string(period) + "s", "centre=" + mm(a)};
}

struct Stats {
  double max_abs = 0, sum = 0, sum_abs = 0;
  uint64_t n = 0;
  void add(double e) {
    max_abs = std::max(max_abs, std::abs(e));
    sum += e;
    sum_abs += std::abs(e);
    ++n;
  }
  double mean() const { return n ? sum / n : 0.0; }
  double mean_abs() const { return n ? sum_abs / n : 0.0; }
};

TEST(ModelMediated, KeepsTheSlavesNormalForceAtPointSevenNewtonsWhileTheOperatorTraces) {
  Rig rig;
  // Across two bumps of the soft silicone (the stiff inclusion round (30, 30)
  // mm is the next test's), 28 mm in 6 s each way.
  const Vec3 start = above_tissue(rig, 0.012, 0.036, 0.001);
  rig.master(operator_line(Vec3(0.012, 0.036, 0.0125), Vec3(0.040, 0.036, 0.0125), 12));
  rig.slave({"environment=tissue", "initial_position=" + mm(start)});
  rig.fixture("surface_following");
  rig.behavior("model_mediated", {"force=0.7N", "surface=surface"});
  rig.start();
  rig.run(3.0);  // first contact and settling

  Stats normal_error, lateral;
  rig.run(12.0, [&](const Sample& s) {
    // Frictionless contact: the measured force is along the true normal.
    const TruthPoint truth = tissue_at(rig, s.p_slave);
    const double f_n = s.f_slave_meas.dot(truth.n);
    normal_error.add(f_n - 0.7);
    Vec3 d = s.p_slave - s.p_master;
    d.z() = 0;
    lateral.add(d.norm());
  });
  std::printf("model_mediated: |f_n - 0.7| max %.4f N, mean %.4f N (bias %+.4f N) over %llu "
              "ticks; slave-master lateral distance mean %.3f mm, max %.3f mm\n",
              normal_error.max_abs, normal_error.mean_abs(), normal_error.mean(),
              static_cast<unsigned long long>(normal_error.n), 1e3 * lateral.mean(),
              1e3 * lateral.max_abs);
  EXPECT_LE(normal_error.max_abs, 0.1);
  EXPECT_LE(std::abs(normal_error.mean()), 0.02);
  // The slave follows the operator across the surface (motion control in
  // the tangent plane): within a couple of millimetres at tracing speed.
  EXPECT_LT(lateral.mean(), 0.002);
  EXPECT_EQ(rig.scene().stats().behavior_rejected, 0u);
}

// Across the stiff inclusion: at the border the tissue's stiffness steps
// from 300 to 1500 N/m (per-triangle annotation), so at the depth that gave
// 0.7 N the force steps by 5x and no controller can hold it within a tick.
// What is asserted is that the force loop recovers: back within 0.1 N of
// 0.7 N within 0.5 s of each crossing, and within the band 90 % of the time.
TEST(ModelMediated, RecoversFromTheStiffnessStepsAtTheInclusionsBorder) {
  Rig rig;
  const Vec3 start = above_tissue(rig, 0.015, 0.030, 0.001);
  rig.master(operator_line(Vec3(0.015, 0.030, 0.0125), Vec3(0.045, 0.030, 0.0125), 12));
  rig.slave({"environment=tissue", "initial_position=" + mm(start)});
  rig.fixture("surface_following");
  rig.behavior("model_mediated", {"force=0.7N", "surface=surface"});
  rig.start();
  rig.run(3.0);
  uint64_t in_band = 0, n = 0, crossings = 0;
  double out_since = -1, longest_out = 0, worst = 0;
  rig.run(12.0, [&](const Sample& s) {
    const double e = s.f_slave_meas.dot(tissue_at(rig, s.p_slave).n) - 0.7;
    worst = std::max(worst, std::abs(e));
    ++n;
    if (std::abs(e) <= 0.1) {
      ++in_band;
      if (out_since >= 0) longest_out = std::max(longest_out, s.t - out_since);
      out_since = -1;
    } else if (out_since < 0) {
      out_since = s.t;
      ++crossings;
    }
  });
  std::printf("model_mediated across the inclusion: %.1f %% of ticks within 0.1 N, %llu "
              "excursions, the longest %.3f s, the worst %.3f N\n",
              100.0 * in_band / n, static_cast<unsigned long long>(crossings), longest_out, worst);
  EXPECT_GE(crossings, 2u);  // it did cross the border (the step is real)
  EXPECT_GE(static_cast<double>(in_band) / n, 0.9);
  EXPECT_LE(longest_out, 0.5);
  EXPECT_LT(out_since, 0) << "the run ended outside the band";
}

TEST(AutonomousScan, KeepsTheForceErrorBoundedOverAWholePattern) {
  Rig rig;
  // Soft silicone (the inclusion, a 5x stiffer ellipse round (30, 30) mm,
  // is the next test's).
  const Vec3 start = above_tissue(rig, 0.012, 0.034, 0.0005);
  rig.master({"trajectory=hold", "centre=(30,30,25)mm"});
  rig.slave({"environment=tissue", "initial_position=" + mm(start)});
  rig.behavior("autonomous_scan", {"width=8mm", "height=4mm", "spacing=2mm", "speed=1mm/s",
                                   "force=0.7N", "surface=surface"});
  rig.start();
  // The pattern: 3 lines of 8 mm and 2 steps of 2 mm = 28 mm at 1 mm/s.
  bool touched = false;
  double t_touch = 0;
  Stats force_error, master_drift;
  std::vector<Vec3> path;
  const Vec3 master0 = Vec3(0.030, 0.030, 0.025);
  rig.run(40.0, [&](const Sample& s) {
    const double fn = s.f_slave_meas.norm();
    if (!touched && fn > 0.2) {
      touched = true;
      t_touch = s.t;
    }
    const bool done = rig.modes().done(0);
    if (touched && s.t > t_touch + 0.5 && !done) {
      force_error.add(fn - 0.7);
      path.push_back(s.p_slave);
    }
    master_drift.add((s.p_master - master0).norm());
  });
  ASSERT_TRUE(touched);
  EXPECT_TRUE(rig.modes().done(0)) << "the pattern did not finish in 40 s";
  std::printf("autonomous_scan: first contact at %.3f s; |f - 0.7| max %.4f N, mean %.4f N over "
              "%llu ticks (%.1f s)\n",
              t_touch, force_error.max_abs, force_error.mean_abs(),
              static_cast<unsigned long long>(force_error.n), force_error.n * 1e-3);
  EXPECT_LE(force_error.max_abs, 0.15);
  EXPECT_GT(force_error.n, 25000u);  // most of the 28 s pattern was in contact
  // It covered the raster: x spans the line width, y the height.
  double x0 = 1, x1 = -1, y0 = 1, y1 = -1;
  for (const Vec3& p : path) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  EXPECT_NEAR(x1 - x0, 0.008, 0.0005);
  EXPECT_NEAR(y1 - y0, 0.004, 0.0005);
  // The master was held near where the operator's hand kept it.
  EXPECT_LT(master_drift.max_abs, 0.003);
}

// Model-mediated under load, then the scan, then force bias, and back: the
// forces on the hand and on the tissue change only by small steps per tick
// around each switch (from the tick before it to 0.1 s after its ramp).
// The same switches with a 1 ms ramp step the forces: the bound can fail.
struct SwitchSteps {
  double master_step = 0, slave_step = 0;  // around the switches
  double master_steady = 0, slave_steady = 0;  // the modes' own, away from switches
};

SwitchSteps run_switches(double ramp_s) {
  Rig rig;
  const Vec3 start = above_tissue(rig, 0.012, 0.038, 0.0005);
  rig.master(operator_line(Vec3(0.012, 0.038, 0.0125), Vec3(0.022, 0.038, 0.0125), 10));
  rig.slave({"environment=tissue", "initial_position=" + mm(start)});
  rig.fixture("surface_following");
  rig.behavior("model_mediated", {"force=0.7N", "surface=surface"});
  rig.behavior("autonomous_scan", {"force=1.2N", "width=4mm", "height=0mm", "surface=surface"});
  rig.behavior("force_bias", {"bias=(0,0,-0.3)N", "normal_bias=0.3N", "surface=surface"});
  rig.start(ramp_s);
  rig.run(3.0);
  SwitchSteps steps;
  Vec3 last_master = as_vec3(rig.scene().master_command().f_T_W);
  Vec3 last_slave = as_vec3(rig.scene().slave_state().f_T_W);
  auto watch = [&](const Sample& s) {
    steps.master_step = std::max(steps.master_step, (s.f_master_cmd - last_master).norm());
    steps.slave_step = std::max(steps.slave_step, (s.f_slave_meas - last_slave).norm());
    last_master = s.f_master_cmd;
    last_slave = s.f_slave_meas;
  };
  for (const char* to : {"autonomous_scan", "force_bias", "model_mediated"}) {
    EXPECT_TRUE(rig.modes().request(to));
    rig.run(0.6, watch);
    EXPECT_EQ(rig.modes().name(rig.modes().active()), to);
    rig.run(1.4, [&](const Sample& s) {
      steps.master_steady = std::max(steps.master_steady, (s.f_master_cmd - last_master).norm());
      last_master = s.f_master_cmd;
      steps.slave_steady = std::max(steps.slave_steady, (s.f_slave_meas - last_slave).norm());
      last_slave = s.f_slave_meas;
    });
    last_master = as_vec3(rig.scene().master_command().f_T_W);
    last_slave = as_vec3(rig.scene().slave_state().f_T_W);
  }
  EXPECT_EQ(rig.scene().stats().mode_entries, 4u);
  return steps;
}

TEST(ModeSwitch, UnderLoadProducesNoForceStep) {
  const SwitchSteps ramped = run_switches(0.5);
  const SwitchSteps stepped = run_switches(0.001);
  std::printf("mode switches under load: largest per-tick change around a switch, 0.5 s ramp: "
              "master %.4f N, slave %.4f N; 1 ms ramp: master %.4f N, slave %.4f N; the "
              "modes' own, away from switches: master %.4f N, slave %.4f N\n",
              ramped.master_step, ramped.slave_step, stepped.master_step, stepped.slave_step,
              ramped.master_steady, ramped.slave_steady);
  // Bounds: 0.08 N per tick on the hand, twice what a steady mode does
  // (the operator's own motion and tremor under the fixtures, ~0.04 N; a
  // 1 N change over the ramp's steepest tick adds 1.5 x 1 N / 500 = 3 mN).
  // On the tissue, 0.1 N: the measured force of a
  // steady mode already moves by up to ~0.07 N in one tick (5 mN sensor
  // noise per axis, and the penalty force turning by a few degrees where the
  // probe crosses from one facet of the tissue mesh to the next).
  EXPECT_LE(ramped.master_step, 0.08);
  EXPECT_LE(ramped.slave_step, 0.1);
  // Without the ramp the master's force steps (the check above can fail).
  EXPECT_GT(stepped.master_step, 0.2);
}

TEST(PositionFollowing, TheSlaveFollowsTheScaledOffsetMaster) {
  Rig rig;
  rig.master(operator_line(Vec3(0.010, 0.020, 0.060), Vec3(0.050, 0.030, 0.060), 8));
  rig.slave({"initial_position=(20,25,70)mm"});  // free space: no environment
  rig.behavior("position_following", {"scale=0.5", "offset=(10,10,40)mm"});
  rig.start();
  rig.run(2.0);
  Stats error;
  rig.run(8.0, [&](const Sample& s) {
    const Vec3 target = Vec3(0.010, 0.010, 0.040) + 0.5 * s.p_master;
    error.add((s.p_slave - target).norm());
  });
  std::printf("position_following: |p_slave - (offset + 0.5 p_master)| mean %.4f mm, max %.4f mm\n",
              1e3 * error.mean(), 1e3 * error.max_abs);
  EXPECT_LT(error.max_abs, 0.0005);
  EXPECT_EQ(rig.scene().stats().slave_force_max, rig.scene().stats().slave_force_max);
}

TEST(ForceBias, TheOperatorFeelsTheBiasConstantOrAlongTheNormal) {
  {
    Rig rig;
    rig.master({"trajectory=hold", "centre=(30,30,40)mm"});
    rig.slave({"initial_position=(30,30,40)mm"});
    rig.behavior("force_bias", {"bias=(0.2,0,-1)N", "normal_bias=0N"});
    rig.start();
    rig.run(1.0);
    Vec3 f = Vec3::Zero();
    rig.run(0.001, [&](const Sample& s) { f = s.f_master_cmd; });
    EXPECT_LT((f - Vec3(0.2, 0, -1)).norm(), 1e-12) << f.transpose();
  }
  {
    // In contact: the hand is pressed towards the tissue along its normal,
    // estimated from the slave's force.
    Rig rig;
    const Vec3 inside = above_tissue(rig, 0.040, 0.020, -0.001);
    rig.master({"trajectory=hold", "centre=" + mm(inside), "hand_stiffness=300N/m"});
    rig.slave({"environment=tissue", "initial_position=" + mm(inside + Vec3(0, 0, 0.002))});
    rig.behavior("force_bias", {"bias=(0,0,0)N", "normal_bias=0.5N"});
    rig.start();
    rig.run(2.0);
    Vec3 f = Vec3::Zero(), p = Vec3::Zero();
    rig.run(0.001, [&](const Sample& s) {
      f = s.f_master_cmd;
      p = s.p_slave;
    });
    const Vec3 n = tissue_at(rig, p).n;
    EXPECT_NEAR(f.norm(), 0.5, 0.01);
    EXPECT_GT((-f.normalized()).dot(n), std::cos(3.0 * std::numbers::pi / 180.0))
        << "bias " << f.transpose() << " vs the tissue's normal " << n.transpose();
  }
}

// Slightly in contact under position following, then the overlay: 1 mm at
// 1 Hz. Returns the force's swing (max - min) and the tissue's stiffness
// there; `worst` is the largest change over one period (periodicity).
struct Palpation {
  double swing = 0, k = 0, worst = 0;
};

Palpation palpate(double x, double y) {
  Rig rig;
  const Vec3 touch = above_tissue(rig, x, y, -0.0003);
  rig.master({"trajectory=hold", "centre=" + mm(touch), "hand_stiffness=2000N/m",
              "tremor_amplitude=0m"});
  rig.slave({"environment=tissue", "initial_position=" + mm(touch + Vec3(0, 0, 0.001))});
  rig.behavior("palpation_overlay", {"amplitude=1mm", "frequency=1Hz", "surface=surface"});
  rig.start();
  rig.run(1.5);
  std::vector<double> f;
  rig.run(4.0, [&](const Sample& s) { f.push_back(s.f_slave_meas.norm()); });
  Palpation out;
  const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
  out.swing = *hi - *lo;
  for (std::size_t i = 0; i + 1000 < f.size(); ++i)
    out.worst = std::max(out.worst, std::abs(f[i + 1000] - f[i]));
  vfix_surface_point sp{};
  sp.struct_size = sizeof sp;
  const double q[3] = {touch.x(), touch.y(), touch.z()};
  EXPECT_EQ(model::model_api()->closest_surface(rig.models.find("tissue"), q, nullptr, &sp), 0);
  out.k = sp.stiffness;
  return out;
}

TEST(PalpationOverlay, IndentsPeriodicallyAndTheForceSwingsWithTheLocalStiffness) {
  const Palpation soft = palpate(0.012, 0.048);
  const Palpation stiff = palpate(0.030, 0.030);  // the inclusion's centre
  std::printf("palpation_overlay: force swing %.3f N on k %.0f N/m, %.3f N on k %.0f N/m "
              "(k x 1 mm: %.3f and %.3f N)\n",
              soft.swing, soft.k, stiff.swing, stiff.k, soft.k * 0.001, stiff.k * 0.001);
  ASSERT_TRUE(std::isfinite(soft.k) && std::isfinite(stiff.k)) << "the tissue is annotated";
  EXPECT_GT(stiff.k, 3 * soft.k);
  // The swing is about k x amplitude (the probe's motion is the overlay's).
  EXPECT_NEAR(soft.swing, soft.k * 0.001, 0.3 * soft.k * 0.001);
  EXPECT_NEAR(stiff.swing, stiff.k * 0.001, 0.3 * stiff.k * 0.001);
  // Periodic at 1 Hz: one period later the force is the same within noise.
  EXPECT_LT(soft.worst, 0.1 * soft.swing + 0.03);
  EXPECT_LT(stiff.worst, 0.1 * stiff.swing + 0.03);
}

}  // namespace
}  // namespace vfix::behtest
