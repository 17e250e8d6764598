// (d) Stability of the simulated devices at loop rates of 100 Hz, 1 kHz and
// 20 kHz: no NaN, bounded energy that does not grow, and the same physics
// whatever the rate the host reads at.
#include "environment.hpp"
#include "plugin_harness.hpp"
#include "teleop_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vfix::simtest {
namespace {

struct EnergyTrace {
  std::vector<double> t, energy;
  std::vector<Vec3> p;
  bool finite = true;
  long contact_losses = 0;  // in-contact -> free transitions after the descent
  double max_in_window(double t0, double t1) const {
    double m = 0.0;
    for (size_t i = 0; i < t.size(); ++i)
      if (t[i] >= t0 && t[i] < t1) m = std::max(m, energy[i]);
    return m;
  }
};

bool finite_state(const vfix_device_state& s) {
  return as_vec3(s.p_WT).allFinite() && as_vec3(s.v_WT_W).allFinite() &&
         as_vec3(s.f_T_W).allFinite();
}

// The master pressed into the wall by the "press" operator. Energy of the
// arm: kinetic + the wall's spring + the hand's spring (its stretch is
// |measured_cf| / k_h when the hand damping term is small; the exact
// stretch is not reported, so the force is used as its proxy: energy-like
// |f|^2 / (2 k_h)).
// A 1 s lap (126 mm/s on the 2 cm circle): the descent ends at 1.15 s, the
// z transient has decayed (e^-15/s) by 2 s, and [2, 4) and [4, 6) hold two
// whole laps each (the tremor's lines, 0.5 Hz apart, repeat every 2 s).
constexpr double kPeriod = 1.0, kSeconds = 6.0;

EnergyTrace master_on_wall(double rate, double wall_k, double wall_b) {
  Library mlib(sim_master_path()), wlib(wall_path());
  Values mv(mlib.descriptor());
  mv.set("trajectory", std::string("press")).set("period", kPeriod);
  Values wv(wlib.descriptor());
  wv.set("stiffness", wall_k).set("damping", wall_b);
  Device master(mlib, mv);
  Fixture wall(wlib, wv);
  master.start();
  const double m = mv.value("mass").number, kh = mv.value("hand_stiffness").number;
  EnergyTrace tr;
  bool in_contact = false;
  run_master_loop(master, &wall, rate, 0, ticks(kSeconds, rate), [&](const TickSample& s) {
    tr.finite = tr.finite && finite_state(s.state) && s.render.f_T_W.allFinite();
    const double pen = std::max(0.0, -s.state.p_WT[2]);
    const Vec3 v = as_vec3(s.state.v_WT_W);
    const double e = 0.5 * m * v.squaredNorm() + 0.5 * wall_k * pen * pen +
                     as_vec3(s.state.f_T_W).squaredNorm() / (2.0 * kh);
    tr.t.push_back(s.t);
    tr.energy.push_back(e);
    tr.p.push_back(as_vec3(s.state.p_WT));
    const bool touching = pen > 0.0;
    if (s.t > 2.0 && in_contact && !touching) ++tr.contact_losses;
    in_contact = touching;
  });
  return tr;
}

class MasterOnWallAtRate : public ::testing::TestWithParam<double> {};

TEST_P(MasterOnWallAtRate, StaysInContactWithBoundedNonGrowingEnergy) {
  const double rate = GetParam();
  // 500 N/m with 2 N*s/m: Colgate's passivity condition for a sampled wall,
  // b_physical > K T / 2 + |B|, holds even at 100 Hz: the arm and hand
  // damp 5.5 N*s/m against 2.5 + 2 = 4.5.
  const EnergyTrace tr = master_on_wall(rate, 500.0, 2.0);
  ASSERT_TRUE(tr.finite);
  EXPECT_EQ(tr.contact_losses, 0);
  // Bounded: the hand pushes with about 0.94 N into 500 N/m, the stored
  // energy ~ 0.94^2 / 2 (1/500 + 1/300) ~ 2.4 mJ; the circle's 126 mm/s
  // adds 2 mJ of kinetic energy. 10 mJ is a generous ceiling.
  const double e_max = tr.max_in_window(0.0, kSeconds);
  record("energy_max_J", e_max);
  record("energy_max_2_4s_J", tr.max_in_window(2.0, 4.0));
  record("energy_max_4_6s_J", tr.max_in_window(4.0, 6.0));
  EXPECT_LT(e_max, 0.010);
  // Not growing: the last two laps hold no more energy than the two
  // before (an unstable loop grows by orders of magnitude).
  EXPECT_LT(tr.max_in_window(4.0, 6.0), 1.2 * tr.max_in_window(2.0, 4.0));
}

INSTANTIATE_TEST_SUITE_P(Rates, MasterOnWallAtRate, ::testing::Values(100.0, 1000.0, 20000.0),
                         [](const auto& param_info) {
                           return std::to_string(static_cast<int>(param_info.param)) + "Hz";
                         });

TEST(MasterOnWall, ActiveWallAt100HzIsCaughtByTheSameChecks) {
  // The negative control: 5000 N/m at 100 Hz needs b > K T / 2 = 25 N*s/m
  // and the arm has 5.5. The sampled wall injects energy; the checks above
  // must see it, or they could not fail.
  const EnergyTrace tr = master_on_wall(100.0, 5000.0, 0.0);
  ASSERT_TRUE(tr.finite);
  record("contact_losses", static_cast<double>(tr.contact_losses));
  record("energy_max_J", tr.max_in_window(0.0, kSeconds));
  const bool caught = tr.contact_losses > 0 || tr.max_in_window(0.0, kSeconds) >= 0.010 ||
                      tr.max_in_window(4.0, 6.0) >= 1.2 * tr.max_in_window(2.0, 4.0);
  EXPECT_TRUE(caught);
  EXPECT_GT(tr.contact_losses, 0) << "an active wall chatters";
}

TEST(MasterRateIndependence, SamePhysicsAt100Hz1kHzAnd20kHz) {
  // No fixture force: the host's rate only decides when the arm is
  // sampled. 100 Hz and 1 kHz integrate with the same 0.1 ms substeps, so
  // they agree to round-off; 20 kHz uses 0.05 ms and agrees to the
  // integrator's first-order error, a few micrometres on a 2 cm circle.
  auto run = [](double rate) {
    Library lib(sim_master_path());
    Values v(lib.descriptor());
    v.set("trajectory", std::string("circle"));
    Device master(lib, v);
    master.start();
    std::vector<Vec3> at_10ms;
    const long every = std::lround(rate / 100.0);
    run_master_loop(master, nullptr, rate, 0, ticks(6.0, rate), [&](const TickSample& s) {
      if (std::lround(s.t * rate) % every == 0) at_10ms.push_back(as_vec3(s.state.p_WT));
    });
    return at_10ms;
  };
  const std::vector<Vec3> a = run(100.0), b = run(1000.0), c = run(20000.0);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  double ab = 0.0, bc = 0.0, motion = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    ab = std::max(ab, (a[i] - b[i]).norm());
    bc = std::max(bc, (b[i] - c[i]).norm());
    motion = std::max(motion, (b[i] - b[0]).norm());
  }
  EXPECT_GT(motion, 0.03);  // it did go round
  record("max_diff_100Hz_1kHz_m", ab);
  record("max_diff_1kHz_20kHz_m", bc);
  EXPECT_LT(ab, 1e-10);
  EXPECT_LT(bc, 2e-5);
}

// ---------------------------------------------------------------------------
// Slave
// ---------------------------------------------------------------------------

class SlaveAtRate : public ::testing::TestWithParam<double> {};

TEST_P(SlaveAtRate, CircleWhilePressingIsStableAndRateIndependent) {
  const double rate = GetParam();
  World world;
  world.add_slab("slab");  // top at z = 0
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("sensor_noise", 0.0).set("environment", std::string("slab"));
  Device slave(lib, v, world.host());
  slave.start();
  const double r = v.value("probe_radius").number, K = v.value("contact_stiffness").number;
  const double m = v.value("mass").number, kp = v.value("kp").number;
  const double max_force = v.value("max_force").number;
  vfix_device_state s = blank_state();
  bool finite = true;
  double f_max = 0.0, e_early = 0.0, e_late = 0.0;
  std::vector<double> fz_late;
  for (long k = 0; k < ticks(8.0, rate); ++k) {
    const double t = static_cast<double>(k) / rate;
    ASSERT_EQ(slave.read(t, s), VFIX_RW_OK);
    finite = finite && finite_state(s);
    const double f = as_vec3(s.f_T_W).norm();
    f_max = std::max(f_max, f);
    const double pen = std::max(0.0, r - s.p_WT[2]);
    // Kinetic + contact spring + the motor's spring at its force.
    const double e = 0.5 * m * as_vec3(s.v_WT_W).squaredNorm() + 0.5 * K * pen * pen +
                     0.5 * f * f / kp;
    if (t >= 2.0 && t < 5.0) e_early = std::max(e_early, e);
    if (t >= 5.0) {
      e_late = std::max(e_late, e);
      fz_late.push_back(s.f_T_W[2]);
    }
    // A 2 cm circle in 3 s (42 mm/s) 1 mm into the surface: frictionless,
    // so the normal force stays K * 1 mm = 1 N while it slides. The
    // windows [2, 5) and [5, 8) are a lap each.
    const double w = 2.0 * M_PI / 3.0;
    const Vec3 target(0.02 * std::cos(w * t), 0.02 * std::sin(w * t), r - 0.001);
    const Vec3 vel(-0.02 * w * std::sin(w * t), 0.02 * w * std::cos(w * t), 0.0);
    ASSERT_EQ(slave.write(t, servo_cp(target, vel)), VFIX_RW_OK);
  }
  ASSERT_TRUE(finite);
  record("force_max_N", f_max);
  record("energy_2_5s_J", e_early);
  record("energy_5_8s_J", e_late);
  // The contact can never hold more than the motors push plus the inertia
  // of a start from 7 mm above at the 50 mm/s limit (K x^2 / 2 = m v^2 / 2
  // -> 2.2 N at most on 1000 N/m): 1.5 x max_force is a hard ceiling, and
  // the controller's force limit (2 N) is what really bounds it.
  EXPECT_LT(f_max, 1.5 * max_force);
  EXPECT_LT(f_max, v.value("force_limit").number + 0.5);
  EXPECT_LT(e_late, 1.2 * e_early);
  for (double fz : fz_late) EXPECT_NEAR(fz, K * 0.001, 0.01) << "rate " << rate;
}

INSTANTIATE_TEST_SUITE_P(Rates, SlaveAtRate, ::testing::Values(100.0, 1000.0, 20000.0),
                         [](const auto& param_info) {
                           return std::to_string(static_cast<int>(param_info.param)) + "Hz";
                         });

}  // namespace
}  // namespace vfix::simtest
