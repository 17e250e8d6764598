// (e) Determinism: the same seed and the same calls give the same states,
// bit for bit; another seed gives others (the seed is really used).
#include "environment.hpp"
#include "plugin_harness.hpp"
#include "teleop_loop.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace vfix::simtest {
namespace {

// Field sizes add up to the struct's: no padding whose bytes could differ.
static_assert(sizeof(vfix_device_state) == 8 + 8 * (1 + 3 + 9 + 3 + 3 + 3 + 3) + 4 * 4);

bool same_bits(const std::vector<vfix_device_state>& a, const std::vector<vfix_device_state>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(vfix_device_state)) == 0;
}

std::vector<vfix_device_state> master_run(double seed) {
  Library mlib(sim_master_path()), wlib(wall_path());
  Values mv(mlib.descriptor());
  mv.set("trajectory", std::string("press")).set("seed", seed);
  Device master(mlib, mv);
  Fixture wall(wlib, Values(wlib.descriptor()));
  master.start();
  std::vector<vfix_device_state> out;
  run_master_loop(master, &wall, 1000.0, 0, 6000,
                  [&](const TickSample& s) { out.push_back(s.state); });
  return out;
}

// Pressing on a slab 1 mm below the start, so that the noise feeds back
// into the motion through the force loop.
std::vector<vfix_device_state> slave_run(double seed) {
  World world;
  world.add_slab("slab", 0.006);
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("seed", seed).set("sensor_noise", 0.02).set("environment", std::string("slab"));
  Device slave(lib, v, world.host());
  slave.start();
  std::vector<vfix_device_state> out;
  vfix_device_state s = blank_state();
  vfix_device_command c = blank_command();
  c.mode = VFIX_CMD_ADMITTANCE;  // the noise feeds back into the motion
  store(Vec3(0.01, 0, 0), c.p_des_WT);
  store(Vec3(0, 0, -1), c.n_d_W);
  c.f_des = 1.0;
  c.admittance_gain = 0.01;
  for (long k = 0; k < 4000; ++k) {
    const double t = static_cast<double>(k) / 1000.0;
    EXPECT_EQ(slave.read(t, s), VFIX_RW_OK);
    out.push_back(s);
    EXPECT_EQ(slave.write(t, c), VFIX_RW_OK);
  }
  return out;
}

TEST(Determinism, MasterSameSeedSameBits) {
  const auto a = master_run(42), b = master_run(42);
  EXPECT_TRUE(same_bits(a, b));
}

TEST(Determinism, MasterOtherSeedOtherTremor) {
  const auto a = master_run(42), b = master_run(43);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_FALSE(same_bits(a, b));
}

TEST(Determinism, SlaveSameSeedSameBits) {
  const auto a = slave_run(7), b = slave_run(7);
  EXPECT_TRUE(same_bits(a, b));
}

TEST(Determinism, SlaveOtherSeedOtherNoise) {
  const auto a = slave_run(7), b = slave_run(8);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_FALSE(same_bits(a, b));
}

TEST(Determinism, InstancesShareNoState) {
  // Two instances interleaved tick by tick give what each gives alone: no
  // hidden global (a shared random stream would break this).
  const auto alone = slave_run(7);
  World world;
  world.add_slab("slab", 0.006);
  Library lib(sim_slave_path());
  Values v(lib.descriptor());
  v.set("seed", 7.0).set("sensor_noise", 0.02).set("environment", std::string("slab"));
  Device a(lib, v, world.host()), b(lib, v, world.host());
  a.start();
  b.start();
  vfix_device_command c = blank_command();
  c.mode = VFIX_CMD_ADMITTANCE;
  store(Vec3(0.01, 0, 0), c.p_des_WT);
  store(Vec3(0, 0, -1), c.n_d_W);
  c.f_des = 1.0;
  c.admittance_gain = 0.01;
  std::vector<vfix_device_state> ra, rb;
  for (long k = 0; k < 4000; ++k) {
    const double t = static_cast<double>(k) / 1000.0;
    vfix_device_state sa = blank_state(), sb = blank_state();
    ASSERT_EQ(a.read(t, sa), VFIX_RW_OK);
    ASSERT_EQ(b.read(t, sb), VFIX_RW_OK);
    ra.push_back(sa);
    rb.push_back(sb);
    ASSERT_EQ(a.write(t, c), VFIX_RW_OK);
    ASSERT_EQ(b.write(t, c), VFIX_RW_OK);
  }
  EXPECT_TRUE(same_bits(alone, ra));
  EXPECT_TRUE(same_bits(alone, rb));
}

}  // namespace
}  // namespace vfix::simtest
