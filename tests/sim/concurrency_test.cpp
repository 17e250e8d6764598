// The simulated devices under the engine's threading: the haptic thread
// reads and writes while the main thread changes runtime parameters, asks
// for info and finally deactivates. Labelled "concurrency" so that the
// ThreadSanitizer preset runs it; in the other presets it checks that
// nothing breaks (finite states, the device ends at zero force).
#include "environment.hpp"
#include "plugin_harness.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace vfix::simtest {
namespace {

TEST(SimConcurrency, ParametersChangeWhileTheHapticThreadRuns) {
  // The slave follows the master onto a slab: the haptic thread queries
  // the engine's model while the main thread changes the contact's stiffness.
  World world;
  world.add_slab("slab", 0.0, 800.0, kNoAnnotation);
  Library ml(sim_master_path()), sl(sim_slave_path());
  Values mv(ml.descriptor());
  mv.set("tremor_amplitude", 0.0);  // hold still, so that zero force is zero
  Values sv(sl.descriptor());
  sv.set("environment", std::string("slab"));
  Device master(ml, mv), slave(sl, sv, world.host());
  master.start();
  slave.start();
  std::atomic<bool> stop{false};
  std::atomic<long> ticks{0};
  std::atomic<bool> finite{true};
  std::thread haptic([&] {
    vfix_device_state m = blank_state(), s = blank_state();
    for (long k = 0; !stop.load(); ++k) {
      const double t = static_cast<double>(k) / 1000.0;
      master.read(t, m);
      slave.read(t, s);
      finite = finite && as_vec3(m.p_WT).allFinite() && as_vec3(s.p_WT).allFinite();
      master.write(t, servo_cf(Vec3(0.1, 0, 0)));
      slave.write(t, servo_cp(as_vec3(m.p_WT)));
      ticks.fetch_add(1);
    }
  });
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(master.set_param("hand_stiffness", 200.0 + i), 0);
    EXPECT_EQ(master.set_param("centre", Vec3(0.001 * i, 0, 0)), 0);
    EXPECT_EQ(slave.set_param("sensor_bias", Vec3(0, 0, 0.001 * i)), 0);
    EXPECT_EQ(slave.set_param("contact_stiffness", 500.0 + i), 0);
    EXPECT_GT(master.info().max_force, 0.0);
    std::this_thread::yield();
  }
  // Wait for real ticks in between, by count, never by a clock.
  while (ticks.load() < 2000) std::this_thread::yield();
  EXPECT_EQ(master.api().deactivate(master.get()), 0);
  EXPECT_EQ(slave.api().deactivate(slave.get()), 0);
  const long after = ticks.load();
  while (ticks.load() < after + 500) std::this_thread::yield();
  stop = true;
  haptic.join();
  EXPECT_TRUE(finite.load());
  // Deactivated: the master no longer pushes; the hand settles on its hold
  // point (3 s is e^-33 of decay) and feels nothing.
  vfix_device_state m = blank_state();
  const long k_end = ticks.load() + 3000;
  for (long k = ticks.load(); k < k_end; ++k) master.read(static_cast<double>(k) / 1000.0, m);
  EXPECT_LT(as_vec3(m.f_T_W).norm(), 1e-3);
  EXPECT_EQ(m.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_DISABLED));
}

}  // namespace
}  // namespace vfix::simtest
