// sim_slave through the C ABI: (c) servo_cp tracking with the resolved-rates
// lag, contact force = stiffness x penetration on a slab, the force sensor's
// bias and noise statistics, the force and motor limits, and the admittance
// mode's split of force and motion.
#include "environment.hpp"
#include "plugin_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vfix::simtest {
namespace {

constexpr double kRate = 1000.0;  // Hz

Vec3 p_of(const vfix_device_state& s) { return as_vec3(s.p_WT); }

TEST(SimSlaveServoCp, TracksARampWithTheResolvedRatesLag) {
  Library lib(sim_slave_path());
  const Vec3 p0(0.0, 0.0, 0.05);  // 5 cm above the plane: free space
  Values v(lib.descriptor());
  v.set("initial_position", p0).set("sensor_noise", 0.0);
  Device slave(lib, v);
  slave.start();
  const double lambda = v.value("rr_gain").number, T = 1.0 / kRate;
  const Vec3 vel(0.01, 0.0, 0.0);  // 10 mm/s

  // Without feed-forward, resolved rates (once per tick, on the position
  // measured at the tick) settle where lambda * lag equals the target's
  // speed: p_cmd then advances by v T a tick, as the target does. The
  // measured lag is exactly v / lambda (0.5 mm); the stage's PD lag is
  // inside the loop and taken up by p_cmd.
  const double expected = vel.norm() / lambda;
  const double ripple = 1e-6;
  (void)T;
  vfix_device_state s = blank_state();
  double max_lag = 0.0;
  std::vector<double> steady;
  for (long k = 0; k < 3000; ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(slave.read(t, s), VFIX_RW_OK);
    const Vec3 target = p0 + vel * t;
    const double lag = (target - p_of(s)).dot(vel.normalized());
    max_lag = std::max(max_lag, lag);
    if (t >= 1.0) {
      steady.push_back(lag);
      // Nothing moves across the motion.
      EXPECT_LT(std::abs(s.p_WT[1] - p0.y()) + std::abs(s.p_WT[2] - p0.z()), 1e-9);
    }
    ASSERT_EQ(slave.write(t, servo_cp(target)), VFIX_RW_OK);
  }
  for (double lag : steady) EXPECT_NEAR(lag, expected, ripple);
  record("expected_lag_m", expected);
  record("final_lag_m", steady.back());
  record("max_lag_m", max_lag);
  // Bounded throughout, the start transient included.
  EXPECT_LT(max_lag, 1.5 * expected);
}

TEST(SimSlaveServoCp, FeedForwardRemovesTheLag) {
  Library lib(sim_slave_path());
  const Vec3 p0(0.0, 0.0, 0.05);
  Values v(lib.descriptor());
  v.set("initial_position", p0).set("sensor_noise", 0.0);
  Device slave(lib, v);
  slave.start();
  const Vec3 vel(0.0, -0.02, 0.0);
  const double T = 1.0 / kRate;
  vfix_device_state s = blank_state();
  for (long k = 0; k < 3000; ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(slave.read(t, s), VFIX_RW_OK);
    const Vec3 target = p0 + vel * t;
    // Feed-forward carries the whole speed: nothing is left for lambda.
    if (t >= 1.0) {
      EXPECT_LT((target - p_of(s)).norm(), 1e-3 * vel.norm() * T + 1e-9) << t;
    }
    ASSERT_EQ(slave.write(t, servo_cp(target, vel)), VFIX_RW_OK);
  }
}

TEST(SimSlaveServoCp, RespectsTheVelocityLimit) {
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("initial_position", Vec3(0, 0, 0.05)).set("velocity_limit", 0.02);
  Device slave(lib, v);
  slave.start();
  vfix_device_state s = blank_state();
  double v_max = 0.0;
  for (long k = 0; k < 2000; ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(slave.read(t, s), VFIX_RW_OK);
    v_max = std::max(v_max, as_vec3(s.v_WT_W).norm());
    ASSERT_EQ(slave.write(t, servo_cp(Vec3(0.5, 0, 0.05))), VFIX_RW_OK);  // far away
  }
  // The limit bounds the command. The stage follows the reference ramp
  // through its PD with velocity feed-forward, (kd s + kp) / (m s^2 +
  // (kd + c) s + kp): zeta 0.75 but a zero at 0.7 omega_n, so the velocity
  // overshoots the step of the ramp's speed before it cruises at the limit.
  EXPECT_GT(v_max, 0.02);
  EXPECT_LT(v_max, 0.02 * 1.25);
  EXPECT_NEAR(s.v_WT_W[0], 0.02, 1e-6);
}

struct PressSamples {
  std::vector<Vec3> f, expected;
};

// Press the probe into a slab whose top is z = 0 with servo_cp and record
// every reading against K pen n - B v.n n (the contact law) plus the bias.
PressSamples press_samples(Values& v, const Vec3& p_des, long settle, long n) {
  World world;
  world.add_slab("slab");
  v.set("environment", std::string("slab"));
  Library lib(sim_slave_path());
  Device slave(lib, v, world.host());
  slave.start();
  const double K = v.value("contact_stiffness").number, B = v.value("contact_damping").number;
  const double r = v.value("probe_radius").number;
  const Vec3 bias = as_vec3(v.value("sensor_bias").vec);
  PressSamples out;
  vfix_device_state s = blank_state();
  for (long k = 0; k < settle + n; ++k) {
    const double t = static_cast<double>(k) / kRate;
    EXPECT_EQ(slave.read(t, s), VFIX_RW_OK);
    if (k >= settle) {
      const double pen = r - s.p_WT[2];
      const double fn = std::max(0.0, K * pen - B * s.v_WT_W[2]);
      out.f.push_back(as_vec3(s.f_T_W));
      out.expected.push_back(Vec3(0, 0, pen > 0 ? fn : 0.0) + bias);
    }
    EXPECT_EQ(slave.write(t, servo_cp(p_des)), VFIX_RW_OK);
  }
  return out;
}

TEST(SimSlaveContact, NoiselessReadingIsContactStiffnessTimesPenetration) {
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("sensor_noise", 0.0);
  const double K = v.value("contact_stiffness").number, r = v.value("probe_radius").number;
  // 1 mm into the slab: 1 N, inside the 2 N force limit, so the position
  // loop gets there and holds.
  const PressSamples p = press_samples(v, Vec3(0, 0, r - 0.001), 2000, 1000);
  for (size_t i = 0; i < p.f.size(); ++i) {
    EXPECT_LT((p.f[i] - p.expected[i]).norm(), 1e-9);
    EXPECT_NEAR(p.f[i].z(), K * 0.001, 1e-6);
  }
}

TEST(SimSlaveContact, SensorBiasAndNoiseMatchTheirParameters) {
  Library lib(sim_slave_path());
  const Vec3 bias(0.1, -0.2, 0.3);
  const double sigma = 0.05;
  Values v(lib.descriptor());
  v.set("sensor_bias", bias).set("sensor_noise", sigma).set("seed", 7.0);
  const double r = v.value("probe_radius").number;
  const long n = 20000;
  const PressSamples p = press_samples(v, Vec3(0.002, -0.001, r - 0.0008), 2000, n);

  // Residuals are the noise alone. With N samples the sample mean has std
  // sigma / sqrt(N) and the sample std has std sigma / sqrt(2 N): 5 of
  // those is a false alarm once in ~3.5 million runs.
  const double N = static_cast<double>(n);
  Vec3 mean = Vec3::Zero();
  for (size_t i = 0; i < p.f.size(); ++i) mean += p.f[i] - p.expected[i];
  mean /= N;
  Vec3 var = Vec3::Zero(), lag1 = Vec3::Zero();
  Eigen::Vector3i within = Eigen::Vector3i::Zero();
  for (size_t i = 0; i < p.f.size(); ++i) {
    const Vec3 d = p.f[i] - p.expected[i] - mean;
    var += d.cwiseProduct(d);
    for (int a = 0; a < 3; ++a) within[a] += std::abs(d[a]) <= sigma ? 1 : 0;
    if (i > 0) lag1 += d.cwiseProduct(p.f[i - 1] - p.expected[i - 1] - mean);
  }
  var /= (N - 1.0);
  const double p1 = 0.682689492;  // P(|x| <= sigma) for a Gaussian
  record("noise_mean_z_N", mean.z());
  record("noise_std_z_N", std::sqrt(var.z()));
  record("within_1sigma_z", within.z() / N);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mean[a], 0.0, 5.0 * sigma / std::sqrt(N)) << "axis " << a;
    EXPECT_NEAR(std::sqrt(var[a]), sigma, 5.0 * sigma / std::sqrt(2.0 * N)) << "axis " << a;
    // White: one reading says nothing about the next.
    EXPECT_NEAR(lag1[a] / (var[a] * N), 0.0, 5.0 / std::sqrt(N)) << "axis " << a;
    // Gaussian, not merely of the right variance.
    EXPECT_NEAR(within[a] / N, p1, 5.0 * std::sqrt(p1 * (1 - p1) / N)) << "axis " << a;
  }
  // The bias is in the reading, not in the physics: the mean reading is
  // contact force + bias.
  Vec3 mean_f = Vec3::Zero();
  for (const Vec3& f : p.f) mean_f += f;
  mean_f /= N;
  const double K = v.value("contact_stiffness").number;
  EXPECT_NEAR(mean_f.x(), bias.x(), 5.0 * sigma / std::sqrt(N));
  EXPECT_NEAR(mean_f.y(), bias.y(), 5.0 * sigma / std::sqrt(N));
  EXPECT_NEAR(mean_f.z(), K * 0.0008 + bias.z(), 5.0 * sigma / std::sqrt(N) + 1e-6);
}

TEST(SimSlaveContact, ForceLimitBoundsThePushIntoTheSurface) {
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("sensor_noise", 0.0);
  const double r = v.value("probe_radius").number, f_max = v.value("force_limit").number;
  // 5 mm into 1000 N/m would take 5 N; the controller stops pushing once
  // the probe applies force_limit (2 N). What gets past is the motion of the
  // tick that crossed it.
  const PressSamples p = press_samples(v, Vec3(0, 0, r - 0.005), 3000, 500);
  record("force_held_N", p.f.back().z());
  for (const Vec3& f : p.f) {
    EXPECT_GE(f.z(), f_max);
    EXPECT_LT(f.z(), f_max + 0.1);
  }
}

TEST(SimSlaveContact, MotorLimitBoundsThePushIntoTheSurface) {
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("sensor_noise", 0.0).set("max_force", 0.5);
  const double r = v.value("probe_radius").number, K = v.value("contact_stiffness").number;
  // 1 mm into 1000 N/m takes 1 N; the motors have 0.5 N. The following-
  // error bound keeps p_cmd 0.5 mm ahead instead of winding it up, and
  // the stage rests where the saturated motors balance the tissue.
  const PressSamples p = press_samples(v, Vec3(0, 0, r - 0.001), 3000, 500);
  for (const Vec3& f : p.f) EXPECT_NEAR(f.z(), 0.5, 1e-6);
  EXPECT_NEAR(p.f.back().z() / K, 0.0005, 1e-9);
}

TEST(SimSlaveAdmittance, RegulatesTheReadForceAlongNdAndFollowsAcrossIt) {
  World world;
  world.add_slab("slab");
  Library lib(sim_slave_path());
  const Vec3 bias(0.0, 0.0, 0.2);
  Values v(lib.descriptor());
  v.set("environment", std::string("slab")).set("sensor_noise", 0.0).set("sensor_bias", bias);
  const double K = v.value("contact_stiffness").number, r = v.value("probe_radius").number;
  v.set("initial_position", Vec3(0, 0, r + 0.0005));
  Device slave(lib, v, world.host());
  slave.start();
  const double f_des = 0.7;
  // z of x_des must not matter (projected away); push down, into the slab.
  const vfix_device_command c = admittance(Vec3(0.004, -0.003, 0.5), Vec3(0, 0, -1), f_des);
  vfix_device_state s = blank_state();
  for (long k = 0; k < 8000; ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(slave.read(t, s), VFIX_RW_OK);
    ASSERT_EQ(slave.write(t, c), VFIX_RW_OK);
  }
  // The controller regulates what the sensor reads: the probe pushes with
  // f_des as read, f_des - bias in truth (a biased sensor's real error).
  // The integral's slow pole (0.1/s) leaves a few mN after 8 s.
  EXPECT_NEAR(s.f_T_W[2], f_des, 5e-3);
  EXPECT_NEAR(K * (r - s.p_WT[2]), f_des - bias.z(), 5e-3);
  EXPECT_NEAR(s.p_WT[0], 0.004, 1e-6);
  EXPECT_NEAR(s.p_WT[1], -0.003, 1e-6);
}

TEST(SimSlaveNone, StopsWhereItIs) {
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("initial_position", Vec3(0, 0, 0.05));
  Device slave(lib, v);
  slave.start();
  vfix_device_state s = blank_state();
  for (long k = 0; k < 500; ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(slave.read(t, s), VFIX_RW_OK);
    ASSERT_EQ(slave.write(t, servo_cp(Vec3(0.1, 0, 0.05))), VFIX_RW_OK);
  }
  ASSERT_GT(as_vec3(s.v_WT_W).norm(), 0.01);
  double x_stop = 0.0;
  for (long k = 500; k < 2000; ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(slave.read(t, s), VFIX_RW_OK);
    if (k == 1000) x_stop = s.p_WT[0];
    ASSERT_EQ(slave.write(t, blank_command()), VFIX_RW_OK);
  }
  EXPECT_LT(as_vec3(s.v_WT_W).norm(), 1e-6);
  EXPECT_NEAR(s.p_WT[0], x_stop, 1e-6);
}

}  // namespace
}  // namespace vfix::simtest
