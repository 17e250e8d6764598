// The simulated devices' ABI behaviour: lifecycle, refusals, stale
// commands, time running backwards, older hosts' smaller structs.
#include "environment.hpp"
#include "plugin_harness.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <limits>
#include <cstring>
#include <string>

namespace vfix::simtest {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SimDevices, InfoDeclaresRolesModesAndLimits) {
  Library ml(sim_master_path()), sl(sim_slave_path());
  Device m(ml, Values(ml.descriptor())), s(sl, Values(sl.descriptor()));
  EXPECT_EQ(m.info().role, static_cast<uint32_t>(VFIX_ROLE_MASTER));
  EXPECT_EQ(m.info().command_modes, VFIX_CMD_SERVO_CF);
  EXPECT_DOUBLE_EQ(m.info().max_force, 5.0);
  EXPECT_DOUBLE_EQ(m.info().watchdog, 0.030);
  EXPECT_EQ(s.info().role, static_cast<uint32_t>(VFIX_ROLE_SLAVE));
  EXPECT_EQ(s.info().command_modes, VFIX_CMD_SERVO_CP | VFIX_CMD_ADMITTANCE);
  EXPECT_DOUBLE_EQ(s.info().max_force, 20.0);
}

TEST(SimMaster, UnknownTrajectoryIsRefusedWithTheChoices) {
  Library lib(sim_master_path());
  Values v(lib.descriptor());
  v.set("trajectory", std::string("zigzag"));
  char error[256] = {0};
  const vfix_plugin_factory& f = lib.factory();
  void* inst = f.create_plugin(&f, 0, nullptr, v.data(), error, sizeof error);
  EXPECT_EQ(inst, nullptr);
  EXPECT_NE(std::string(error).find("zigzag"), std::string::npos) << error;
  EXPECT_NE(std::string(error).find("hold, line, circle, press"), std::string::npos) << error;
  if (inst != nullptr) f.destroy_plugin(&f, 0, inst);
}

TEST(SimMaster, EveryTrajectoryNameIsAccepted) {
  Library lib(sim_master_path());
  for (const char* name : {"hold", "line", "circle", "press"}) {
    Values v(lib.descriptor());
    v.set("trajectory", std::string(name));
    Device d(lib, v);
    d.start();
  }
}

TEST(SimMaster, ReadsWhileInactiveRefusesCommandsUntilActive) {
  Library lib(sim_master_path());
  Device d(lib, Values(lib.descriptor()));
  vfix_device_state s = blank_state();
  EXPECT_EQ(d.read(0.0, s), VFIX_RW_ERROR);  // unconfigured
  char error[256];
  ASSERT_EQ(d.api().configure(d.get(), error, sizeof error), 0);
  EXPECT_EQ(d.read(0.0, s), VFIX_RW_OK);
  EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_DISABLED));
  EXPECT_EQ(s.valid, VFIX_MEASURED_CP | VFIX_MEASURED_CV | VFIX_MEASURED_CF);
  EXPECT_EQ(d.write(0.0, servo_cf(Vec3(1, 0, 0))), VFIX_RW_ERROR);
  ASSERT_EQ(d.api().activate(d.get(), error, sizeof error), 0);
  EXPECT_EQ(d.read(0.001, s), VFIX_RW_OK);
  EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_ENABLED));
  EXPECT_EQ(s.t_sample, 0.001);
  EXPECT_EQ(s.buttons, 0u);
}

// Run the master with a constant force for `seconds`, then return the state.
vfix_device_state push(const Device& d, double t0, double seconds, const Vec3& f, bool write) {
  vfix_device_state s = blank_state();
  for (long k = 0; k < std::lround(seconds * 1000); ++k) {
    const double t = t0 + static_cast<double>(k) / 1000.0;
    EXPECT_EQ(d.read(t, s), VFIX_RW_OK);
    if (write) {
      EXPECT_EQ(d.write(t, servo_cf(f)), VFIX_RW_OK);
    }
  }
  return s;
}

TEST(SimMaster, DeactivateDropsTheForceAndReactivateDoesNotRestoreIt) {
  Library lib(sim_master_path());
  Values v(lib.descriptor());
  v.set("tremor_amplitude", 0.0);
  Device d(lib, v);
  d.start();
  const Vec3 f(1.5, 0, 0);
  vfix_device_state s = push(d, 0.0, 2.0, f, true);
  ASSERT_NEAR(s.f_T_W[0], -1.5, 1e-6);  // the hand holds against it
  ASSERT_EQ(d.api().deactivate(d.get()), 0);
  s = push(d, 2.0, 2.0, f, false);
  EXPECT_NEAR(as_vec3(s.f_T_W).norm(), 0.0, 1e-6);
  EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_DISABLED));
  char error[256];
  ASSERT_EQ(d.api().activate(d.get(), error, sizeof error), 0);
  s = push(d, 4.0, 2.0, f, false);  // active, but nothing written since
  EXPECT_NEAR(as_vec3(s.f_T_W).norm(), 0.0, 1e-6);
}

TEST(SimMaster, RefusedCommandsHoldZeroForce) {
  Library lib(sim_master_path());
  Values v(lib.descriptor());
  v.set("tremor_amplitude", 0.0);
  Device d(lib, v);
  d.start();
  vfix_device_state s = push(d, 0.0, 1.0, Vec3(0, 1.0, 0), true);
  ASSERT_NEAR(s.f_T_W[1], -1.0, 1e-5);

  vfix_device_command nan_cmd = servo_cf(Vec3(kNaN, 0, 0));
  vfix_device_command ci = servo_cf(Vec3(0, 1.0, 0));
  ci.mode = VFIX_CMD_SERVO_CI;  // not supported by this device
  vfix_device_command short_cmd = servo_cf(Vec3(0, 1.0, 0));
  short_cmd.struct_size = offsetof(vfix_device_command, f_T_W);  // an older host, no force field
  double t = 1.0;
  for (const vfix_device_command& bad : {nan_cmd, ci, short_cmd}) {
    ASSERT_EQ(d.write(t, servo_cf(Vec3(0, 1.0, 0))), VFIX_RW_OK);
    EXPECT_EQ(d.write(t, bad), VFIX_RW_ERROR);
    for (int k = 1; k <= 1000; ++k) ASSERT_EQ(d.read(t + k / 1000.0, s), VFIX_RW_OK);
    t += 1.0;
    EXPECT_NEAR(s.f_T_W[1], 0.0, 1e-4) << "mode " << bad.mode;  // 1 N decayed by e^-11
  }
  EXPECT_EQ(d.write(t, blank_command()), VFIX_RW_OK);  // NONE is always fine
}

TEST(SimDevices, TimeRunningBackwardsIsAnErrorAndMovesNothing) {
  Library lib(sim_slave_path());
  Device d(lib, Values(lib.descriptor()));
  d.start();
  vfix_device_state s = blank_state(), s2 = blank_state();
  ASSERT_EQ(d.read(1.0, s), VFIX_RW_OK);
  ASSERT_EQ(d.write(1.0, servo_cp(Vec3(0.05, 0, 0.01))), VFIX_RW_OK);
  ASSERT_EQ(d.read(1.5, s), VFIX_RW_OK);
  EXPECT_EQ(d.read(1.2, s2), VFIX_RW_ERROR);
  EXPECT_EQ(s2.t_sample, 1.5);
  EXPECT_EQ(std::memcmp(s.p_WT, s2.p_WT, sizeof s.p_WT), 0);
  EXPECT_EQ(d.read(kNaN, s2), VFIX_RW_ERROR);
}

TEST(SimDevices, OlderHostsSmallerStateIsNotOverrun) {
  for (const std::string& path : {sim_master_path(), sim_slave_path()}) {
    Library lib(path);
    Device d(lib, Values(lib.descriptor()));
    d.start();
    vfix_device_state s;
    std::memset(&s, 0xAB, sizeof s);
    const uint32_t size = offsetof(vfix_device_state, f_T_W);
    s.struct_size = size;
    ASSERT_EQ(d.read(0.0, s), VFIX_RW_OK);
    EXPECT_EQ(s.struct_size, size);
    EXPECT_EQ(s.t_sample, 0.0);
    const auto* bytes = reinterpret_cast<const unsigned char*>(&s);
    for (size_t i = size; i < sizeof s; ++i) ASSERT_EQ(bytes[i], 0xAB) << path << " byte " << i;
    s.struct_size = 4;  // cannot even hold the time
    EXPECT_EQ(d.read(0.001, s), VFIX_RW_ERROR);
  }
}

TEST(SimSlave, DeactivateSwitchesTheMotorsOffAndTheSurfacePushesTheProbeOut) {
  World world;
  world.add_slab("slab");
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("sensor_noise", 0.0).set("environment", std::string("slab"));
  Device d(lib, v, world.host());
  d.start();
  const double r = v.value("probe_radius").number;
  vfix_device_state s = blank_state();
  for (long k = 0; k < 2000; ++k) {
    ASSERT_EQ(d.read(k / 1000.0, s), VFIX_RW_OK);
    ASSERT_EQ(d.write(k / 1000.0, servo_cp(Vec3(0, 0, r - 0.001))), VFIX_RW_OK);
  }
  ASSERT_NEAR(s.f_T_W[2], v.value("contact_stiffness").number * 0.001, 1e-3);
  ASSERT_EQ(d.api().deactivate(d.get()), 0);
  for (long k = 2000; k < 3000; ++k) ASSERT_EQ(d.read(k / 1000.0, s), VFIX_RW_OK);
  EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_DISABLED));
  EXPECT_LT(as_vec3(s.f_T_W).norm(), 1e-9);
  EXPECT_GE(s.p_WT[2], r);
  // Re-activated with no new command: it holds where it is, not the old target.
  char error[256];
  ASSERT_EQ(d.api().activate(d.get(), error, sizeof error), 0);
  const double z = s.p_WT[2];
  for (long k = 3000; k < 4000; ++k) ASSERT_EQ(d.read(k / 1000.0, s), VFIX_RW_OK);
  EXPECT_NEAR(s.p_WT[2], z, 1e-4);
  EXPECT_LT(as_vec3(s.f_T_W).norm(), 1e-9);
}

TEST(SimSlave, RefusesBadAdmittanceCommands) {
  Library lib(sim_slave_path());
  Device d(lib, Values(lib.descriptor()));
  d.start();
  vfix_device_state s = blank_state();
  ASSERT_EQ(d.read(0.0, s), VFIX_RW_OK);
  vfix_device_command c = blank_command();
  c.mode = VFIX_CMD_ADMITTANCE;
  c.admittance_gain = -1.0;
  EXPECT_EQ(d.write(0.0, c), VFIX_RW_ERROR);
  c.admittance_gain = 0.001;
  c.f_des = kNaN;
  EXPECT_EQ(d.write(0.0, c), VFIX_RW_ERROR);
  c.f_des = 1.0;
  EXPECT_EQ(d.write(0.0, c), VFIX_RW_OK);
  c.mode = VFIX_CMD_SERVO_CF;
  EXPECT_EQ(d.write(0.0, c), VFIX_RW_ERROR);
}

}  // namespace
}  // namespace vfix::simtest
