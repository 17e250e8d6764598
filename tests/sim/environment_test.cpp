// sim_slave against surface models of the scene (engine/sim's SurfaceContact
// through the plugin, in closed loop): contact force = k x depth, per-region
// stiffness, the sensor's bias, free space without a model, and the
// admittance command's force regulation on a slab and on the deformed phantom.
#include "environment.hpp"
#include "plugin_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vfix::simtest {
namespace {

constexpr double kRate = 1000.0;  // Hz

// Holds the probe with servo_cp at p_des for `seconds` from t_start; the
// last reading.
vfix_device_state hold_at(const Device& slave, const Vec3& p_des, double seconds,
                          double t_start = 0.0) {
  vfix_device_state s = blank_state();
  for (long k = 0; k < std::lround(seconds * kRate); ++k) {
    const double t = t_start + static_cast<double>(k) / kRate;
    EXPECT_EQ(slave.read(t, s), VFIX_RW_OK);
    EXPECT_EQ(slave.write(t, servo_cp(p_des)), VFIX_RW_OK);
  }
  return s;
}

TEST(SimSlaveEnvironment, ContactForceIsStiffnessTimesDepthOnASlab) {
  World world;
  world.add_slab("slab");
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("environment", std::string("slab")).set("sensor_noise", 0.0);
  const double K = v.value("contact_stiffness").number, r = v.value("probe_radius").number;
  for (const double depth : {0.0002, 0.0005, 0.0012}) {
    v.set("initial_position", Vec3(0.01, -0.02, r + 0.002));
    Device slave(lib, v, world.host());
    slave.start();
    // Resolved rates hold the measured centre on x_des exactly: the PD's
    // following error is taken up by p_cmd, not by the position.
    const vfix_device_state s = hold_at(slave, Vec3(0.01, -0.02, r - depth), 3.0);
    EXPECT_NEAR(r - s.p_WT[2], depth, 1e-9);
    EXPECT_NEAR(s.f_T_W[2], K * depth, 1e-6) << depth;
    EXPECT_NEAR(s.f_T_W[0], 0.0, 1e-12);  // frictionless, flat
    EXPECT_NEAR(s.f_T_W[1], 0.0, 1e-12);
  }
}

TEST(SimSlaveEnvironment, EachRegionPushesWithItsOwnStiffness) {
  World world;
  world.add_slab("tissue", 0.0, 300.0, 1500.0);  // soft for x < 0, an inclusion for x > 0
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("environment", std::string("tissue")).set("sensor_noise", 0.0);
  const double r = v.value("probe_radius").number, depth = 0.0005;
  double f[2];
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? -0.03 : 0.03;
    v.set("initial_position", Vec3(x, 0, r + 0.001));
    Device slave(lib, v, world.host());
    slave.start();
    f[side] = hold_at(slave, Vec3(x, 0, r - depth), 3.0).f_T_W[2];
  }
  record("force_soft_N", f[0]);
  record("force_inclusion_N", f[1]);
  EXPECT_NEAR(f[0], 300.0 * depth, 1e-6);
  EXPECT_NEAR(f[1], 1500.0 * depth, 1e-6);
}

TEST(SimSlaveEnvironment, NoEnvironmentNoForce) {
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("sensor_noise", 0.0);  // environment "" (the default): free space
  Device slave(lib, v);
  slave.start();
  // Straight through where a surface would be.
  const vfix_device_state s = hold_at(slave, Vec3(0, 0, -0.01), 2.0);
  EXPECT_NEAR(s.p_WT[2], -0.01, 1e-9);
  EXPECT_EQ(as_vec3(s.f_T_W), Vec3::Zero());
}

TEST(SimSlaveEnvironment, TheSensorBiasIsInTheReading) {
  World world;
  world.add_slab("slab");
  Library lib(sim_slave_path());
  const Vec3 bias(0.05, -0.1, 0.2);
  Values v(lib.descriptor());
  v.set("environment", std::string("slab")).set("sensor_noise", 0.0).set("sensor_bias", bias);
  const double K = v.value("contact_stiffness").number, r = v.value("probe_radius").number;
  Device slave(lib, v, world.host());
  slave.start();
  // In free space the reading is the bias alone; in contact, contact + bias.
  const vfix_device_state s0 = hold_at(slave, Vec3(0, 0, r + 0.002), 0.5);
  EXPECT_LT((as_vec3(s0.f_T_W) - bias).norm(), 1e-12);
  const vfix_device_state s1 = hold_at(slave, Vec3(0, 0, r - 0.001), 3.0, 0.5);
  EXPECT_LT((as_vec3(s1.f_T_W) - (bias + Vec3(0, 0, K * 0.001))).norm(), 1e-6);
}

TEST(SimSlaveEnvironment, AnUnknownEnvironmentIsRefusedAtCreation) {
  World world;
  world.add_slab("slab");
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("environment", std::string("tisue"));
  char error[256] = {0};
  void* inst = lib.factory().create_plugin(&lib.factory(), 0, world.host(), v.data(), error,
                                           sizeof error);
  EXPECT_EQ(inst, nullptr);
  EXPECT_NE(std::string(error).find("tisue"), std::string::npos) << error;
  if (inst != nullptr) lib.factory().destroy_plugin(&lib.factory(), 0, inst);
}

struct ForceRun {
  std::vector<double> t, f;  // s, N: force the probe applies along n_d
  double settle_time = -1;   // s: from then on within the band
  double overshoot = 0;      // N above f_des
  double rms_late = 0;       // N, error RMS over the last `late` seconds
  double max_late = 0;       // N, largest |error| over the last `late` seconds
};

ForceRun press(const Device& slave, const Vec3& p_des, const Vec3& n_d, double f_des, double seconds,
               double band, double late, double rate = kRate) {
  ForceRun run;
  vfix_device_state s = blank_state();
  const long n = std::lround(seconds * rate);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate;
    EXPECT_EQ(slave.read(t, s), VFIX_RW_OK);
    const double f = -as_vec3(s.f_T_W).dot(n_d);
    run.t.push_back(t);
    run.f.push_back(f);
    EXPECT_EQ(slave.write(t, admittance(p_des, n_d, f_des)), VFIX_RW_OK);
  }
  double sq = 0;
  long m = 0;
  for (size_t i = 0; i < run.f.size(); ++i) {
    const double e = run.f[i] - f_des;
    run.overshoot = std::max(run.overshoot, e);
    if (std::abs(e) > band) run.settle_time = -1;
    else if (run.settle_time < 0) run.settle_time = run.t[i];
    if (run.t[i] >= seconds - late) {
      sq += e * e;
      ++m;
      run.max_late = std::max(run.max_late, std::abs(e));
    }
  }
  run.rms_late = std::sqrt(sq / static_cast<double>(std::max(m, 1L)));
  return run;
}

// The tuning the defaults are chosen for (docs/simulator.md): 0.7 N against
// 1000 N/m tissue, from 0.5 mm above it, sensor noise on.
TEST(SimSlaveAdmittance, DefaultsSettleOnTissueFastWithoutOvershoot) {
  World world;
  world.add_slab("tissue", 0.0, 1000.0, 1000.0);
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  const double r = v.value("probe_radius").number;
  v.set("environment", std::string("tissue")).set("initial_position", Vec3(0, 0, r + 0.0005));
  Device slave(lib, v, world.host());
  slave.start();
  const ForceRun run = press(slave, Vec3(0, 0, 0), Vec3(0, 0, -1), 0.7, 5.0, 0.05, 2.0);
  record("settle_time_s", run.settle_time);
  record("overshoot_N", run.overshoot);
  record("rms_error_last_2s_N", run.rms_late);
  record("max_error_last_2s_N", run.max_late);
  EXPECT_GE(run.settle_time, 0.0) << "never settled";
  EXPECT_LT(run.settle_time, 0.5);
  EXPECT_LT(run.overshoot, 0.1);
  // Stable: what is left is the sensor noise (5 mN) through the loop.
  EXPECT_LT(run.rms_late, 0.01);
  EXPECT_LT(run.max_late, 0.05);
}

// The same loop at other tick rates: the MLC runs once per tick with the
// tick's dt, the LLC in 0.1 ms substeps; slower ticks are slower, not unstable.
class AdmittanceAtRate : public ::testing::TestWithParam<double> {};

TEST_P(AdmittanceAtRate, StableAndOnTarget) {
  const double rate = GetParam();
  World world;
  world.add_slab("tissue", 0.0, 1000.0, 1000.0);
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  const double r = v.value("probe_radius").number;
  v.set("environment", std::string("tissue")).set("initial_position", Vec3(0, 0, r + 0.0005));
  Device slave(lib, v, world.host());
  slave.start();
  const ForceRun run = press(slave, Vec3(0, 0, 0), Vec3(0, 0, -1), 0.7, 4.0, 0.05, 1.5, rate);
  record("settle_time_s", run.settle_time);
  record("overshoot_N", run.overshoot);
  EXPECT_GE(run.settle_time, 0.0);
  EXPECT_LT(run.settle_time, 1.0);
  EXPECT_LT(run.overshoot, 0.1);
  EXPECT_LT(run.max_late, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Rates, AdmittanceAtRate, ::testing::Values(200.0, 1000.0, 10000.0),
                         [](const auto& param_info) {
                           return std::to_string(static_cast<int>(param_info.param)) + "Hz";
                         });

// The ground truth the slave explores: the deformed phantom (mm asset), with
// its per-face stiffness. Pressing down with 0.7 N, sensor noise on.
TEST(SimSlaveAdmittance, SettlesOnTheDeformedPhantomAndHolds) {
  World world;
  world.load_mm("tissue", deformed_phantom_path());
  Library lib(sim_slave_path());
  for (const Vec3& xy : {Vec3(0.030, 0.030, 0), Vec3(0.012, 0.040, 0), Vec3(0.045, 0.020, 0)}) {
    Values v(lib.descriptor());
    // Above the highest top (12 mm + 5.5 mm bump + 4.5 mm of deformation).
    v.set("environment", std::string("tissue")).set("initial_position", Vec3(xy.x(), xy.y(), 0.026));
    Device slave(lib, v, world.host());
    slave.start();
    const Vec3 n_d(0, 0, -1);
    const ForceRun run = press(slave, Vec3(xy.x(), xy.y(), 0), n_d, 0.7, 6.0, 0.05, 3.0);
    record("settle_time_s", run.settle_time);
    record("overshoot_N", run.overshoot);
    record("max_error_last_3s_N", run.max_late);
    EXPECT_GE(run.settle_time, 0.0) << xy.transpose();
    EXPECT_LT(run.settle_time, 3.0) << xy.transpose();
    EXPECT_LT(run.max_late, 0.05) << xy.transpose();
    EXPECT_LT(run.overshoot, 0.1) << xy.transpose();
  }
}

}  // namespace
}  // namespace vfix::simtest
