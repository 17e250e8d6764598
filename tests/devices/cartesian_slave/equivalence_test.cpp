// One scene, two slaves: sim_slave (the simulator in the plugin) and
// cartesian_slave talking to the slave emulator (the same simulator behind
// the network protocol) must behave alike, so that a script runs unchanged
// against either. Run in lock step (the emulator stepped by the test, each
// datagram awaited) so that both see the same commands at the same times;
// then the stage's trajectory and the sensor's readings agree to rounding.
#include "environment.hpp"
#include "slave_rig.hpp"

#include "emulate/slave_emulator.hpp"
#include "sim/surface_contact.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>

namespace vfix::slavetest {
namespace {

double default_of(const simtest::Library& lib, const std::string& name) {
  simtest::Values v(lib.descriptor());
  return v.value(name).number;
}

TEST(SlaveEquivalence, EmulatorDefaultsAreSimSlaves) {
  simtest::Library sim(simtest::sim_slave_path());
  const sim::SlaveModelParams m = emulate::default_slave_model_params();
  const control::SlaveControllerParams c = emulate::default_slave_controller_params();
  EXPECT_EQ(m.stage.mass, default_of(sim, "mass"));
  EXPECT_EQ(m.stage.damping, default_of(sim, "damping"));
  EXPECT_EQ(m.llc.kp.x(), default_of(sim, "kp"));
  EXPECT_EQ(m.llc.kd.x(), default_of(sim, "kd"));
  EXPECT_EQ(m.llc.force_limit, default_of(sim, "max_force"));
  EXPECT_EQ(m.contact.default_stiffness, default_of(sim, "contact_stiffness"));
  EXPECT_EQ(m.contact.damping, default_of(sim, "contact_damping"));
  EXPECT_EQ(m.contact.probe_radius, default_of(sim, "probe_radius"));
  EXPECT_EQ(m.sensor_noise_std, default_of(sim, "sensor_noise"));
  EXPECT_EQ(c.velocity_limit, default_of(sim, "velocity_limit"));
  EXPECT_EQ(c.k_rr.x(), default_of(sim, "rr_gain"));
  EXPECT_EQ(c.admittance_gain, default_of(sim, "admittance_gain"));
  EXPECT_EQ(c.force_integral_gain, default_of(sim, "force_integral_gain"));
  EXPECT_EQ(c.force_integral_limit, default_of(sim, "force_integral_limit"));
  EXPECT_EQ(c.force_limit, default_of(sim, "force_limit"));
  EXPECT_EQ(c.max_following_error, default_of(sim, "max_following_error"));
  simtest::Values v(sim.descriptor());
  EXPECT_EQ(Vec3(emulate::SlaveEmulatorConfig{}.initial_position),
            as_vec3(v.value("initial_position").vec));
  EXPECT_EQ(emulate::SlaveEmulatorConfig{}.seed, static_cast<uint64_t>(default_of(sim, "seed")));
}

// The command at tick k: approach, press, slide along the surface, lift.
vfix_device_command script(int k) {
  const double t = 0.001 * k;
  if (k < 600) return simtest::admittance(Vec3(0, 0, 0.01), Vec3(0, 0, -1), 0.7);
  if (k < 1400)
    return simtest::admittance(Vec3(0.004 * (t - 0.6), 0, 0.01), Vec3(0, 0, -1), 0.5 + 0.3 * (t - 0.6));
  return simtest::servo_cp(Vec3(0.0032, 0.001, 0.012));
}

TEST(SlaveEquivalence, SameCommandsSameSlave) {
  simtest::World world;
  world.add_slab("slab", 0.0, 800.0, 1500.0);  // two tissues, the probe crosses x = 0

  simtest::Library sim_lib(simtest::sim_slave_path());
  simtest::Values sv(sim_lib.descriptor());
  sv.set("environment", std::string("slab"));
  simtest::Device sim(sim_lib, sv, world.host());
  sim.start();

  emulate::SlaveEmulator emu(emulate::SlaveEmulatorConfig{},
                             sim::SurfaceContact(sdk::SurfaceModel(world.host(), "slab")));
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  simtest::Library net_lib(cartesian_slave_path());
  simtest::Values nv = slave_values(net_lib, emu.local().port, 0.0);
  // The ticks here are simulated and the link's silence is judged on them;
  // the plugin's no-write watchdog runs on the wall clock, and a loaded
  // machine may pause this loop for more than the default 30 ms between
  // two writes. Its longest setting keeps it out of the comparison.
  nv.set("watchdog", 1.0);
  simtest::Device net(net_lib, nv);
  net.start();
  // The hold configure() sent tells the emulator where vfix is.
  bool heard = false;
  for (int i = 0; i < 4000 && !heard; ++i) {
    heard = emu.receive_and_command(0.0, /*require_command=*/true);
    if (!heard) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_TRUE(heard);

  double max_dp = 0, max_df = 0, max_f = 0;
  vfix_device_state a = simtest::blank_state(), b = simtest::blank_state();
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.001 * k;
    // The slave's half of the tick, then vfix's read, write, and the
    // slave's other half: sim_slave's read-then-write order.
    emu.advance_and_send(t);
    ASSERT_EQ(sim.read(t, a), VFIX_RW_OK);
    const uint64_t before = handled(link_stats(net));
    ASSERT_TRUE(read_until_handled(net, t, before, b)) << "tick " << k;
    ASSERT_EQ(b.t_sample, t);
    const vfix_device_command cmd = script(k);
    ASSERT_EQ(sim.write(t, cmd), VFIX_RW_OK);
    ASSERT_EQ(net.write(t, cmd), VFIX_RW_OK);
    bool applied = false;
    for (int i = 0; i < 4000 && !applied; ++i) {
      applied = emu.receive_and_command(t, /*require_command=*/true);
      if (!applied) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    ASSERT_TRUE(applied) << "tick " << k;
    max_dp = std::max(max_dp, (as_vec3(a.p_WT) - as_vec3(b.p_WT)).norm());
    max_df = std::max(max_df, (as_vec3(a.f_T_W) - as_vec3(b.f_T_W)).norm());
    max_f = std::max(max_f, as_vec3(a.f_T_W).norm());
  }
  simtest::record("max_position_difference_m", max_dp);
  simtest::record("max_force_difference_N", max_df);
  EXPECT_GT(max_f, 0.4);  // it did touch and press
  EXPECT_LT(max_dp, 1e-9);
  EXPECT_LT(max_df, 1e-6);
  EXPECT_NEAR(b.p_WT[0], 0.0032, 2e-4);  // and ended where it was sent
  EXPECT_EQ(link_stats(net).silent_trips, 0u);
}

}  // namespace
}  // namespace vfix::slavetest
