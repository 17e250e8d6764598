// sim_slave through the C ABI: (c) servo_cp tracking with the resolved-rates
// lag, contact force = stiffness x penetration, and the force sensor's bias
// and noise statistics; the basic admittance mode.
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

  // Without feed-forward, resolved rates settle where lambda * lag equals
  // the target's speed: lag = v / lambda (0.5 mm). The target is sampled
  // once per tick and held, a delay of T/2 on average: + v T/2, and the
  // read instants ripple within +-v T/2 around that mean.
  const double expected = vel.norm() * (1.0 / lambda + 0.5 * T);
  const double ripple = 0.5 * vel.norm() * T + 1e-6;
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
    // Held target: lags the continuous one by at most v T.
    if (t >= 1.0) {
      EXPECT_LT((target - p_of(s)).norm(), vel.norm() * T + 1e-6) << t;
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
  // The limit bounds the command. The stage follows it through its PD,
  // (kd s + kp) / (m s^2 + (kd + c) s + kp): zeta 0.75 but a zero at
  // 0.7 omega_n, so the velocity overshoots a step by ~17 % before it
  // cruises at the limit.
  EXPECT_GT(v_max, 0.02);
  EXPECT_LT(v_max, 0.02 * 1.25);
  EXPECT_NEAR(s.v_WT_W[0], 0.02, 1e-6);
}

struct PressSamples {
  std::vector<Vec3> f, expected;
};

// Press the probe into the plane at z = 0 with servo_cp and record every
// reading against K pen n - B v.n n (the contact law) plus the bias.
PressSamples press_samples(const Values& v, const Vec3& p_des, long settle, long n) {
  Library lib(sim_slave_path());
  Device slave(lib, v);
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
  // 1 mm into the plane: 10 N, inside the 20 N the motors have, so the
  // position loop gets there and holds.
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

TEST(SimSlaveContact, MotorLimitBoundsThePushIntoTheSurface) {
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("sensor_noise", 0.0).set("max_force", 8.0);
  const double r = v.value("probe_radius").number, K = v.value("contact_stiffness").number;
  // 5 mm into a 10 kN/m surface would take 50 N; the motors have 8 N, and
  // the anti-windup keeps the stage at that instead of winding up.
  const PressSamples p = press_samples(v, Vec3(0, 0, r - 0.005), 3000, 500);
  for (const Vec3& f : p.f) EXPECT_NEAR(f.z(), 8.0, 1e-6);
  EXPECT_NEAR(p.f.back().z() / K, 0.0008, 1e-9);
}

TEST(SimSlaveAdmittance, RegulatesTheReadForceAlongNdAndFollowsAcrossIt) {
  Library lib(sim_slave_path());
  const Vec3 bias(0.0, 0.0, 0.2);
  Values v(lib.descriptor());
  v.set("sensor_noise", 0.0).set("sensor_bias", bias).set("initial_position", Vec3(0, 0, 0.005));
  Device slave(lib, v);
  slave.start();
  const double K = v.value("contact_stiffness").number, r = v.value("probe_radius").number;
  const double f_des = 2.0;
  vfix_device_command c = blank_command();
  c.mode = VFIX_CMD_ADMITTANCE;
  store(Vec3(0.004, -0.003, 0.5), c.p_des_WT);  // z of x_des must not matter
  store(Vec3(0, 0, -1), c.n_d_W);               // push down, into the plane
  c.f_des = f_des;
  c.admittance_gain = 0.002;  // m/(N*s): 20/s of force-loop gain on 10 kN/m
  vfix_device_state s = blank_state();
  for (long k = 0; k < 4000; ++k) {
    const double t = static_cast<double>(k) / kRate;
    ASSERT_EQ(slave.read(t, s), VFIX_RW_OK);
    ASSERT_EQ(slave.write(t, c), VFIX_RW_OK);
  }
  // The controller regulates what the sensor reads: the probe pushes with
  // f_des as read, f_des - bias in truth (a biased sensor's real error).
  EXPECT_NEAR(s.f_T_W[2], f_des, 1e-6);
  EXPECT_NEAR(K * (r - s.p_WT[2]), f_des - bias.z(), 1e-5);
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
