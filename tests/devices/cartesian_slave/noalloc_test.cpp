// read() and write() of cartesian_slave allocate nothing, lock nothing and
// throw nothing, for good traffic, bad traffic, a foreign sender, far-ahead
// and rebased sequences, silence and refused commands alike (the rtguard
// interposer counts on the calling thread).
#include "slave_rig.hpp"

#include "core/rt_guard.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace vfix::slavetest {
namespace {

TEST(CartesianSlaveRealTime, ReadAndWriteDoNotAllocate) {
  ASSERT_TRUE(rt::available());
  simtest::Library lib(cartesian_slave_path());
  FakeSlave fake;
  simtest::Device dev(lib, slave_values(lib, fake.port(), 0.0));
  dev.start();
  wire::CommandPacket hello;
  ASSERT_TRUE(fake.receive_command(hello));

  vfix_device_state s = simtest::blank_state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const vfix_device_command cmds[] = {
      simtest::admittance(Vec3(0, 0, 0.01), Vec3(0, 0, -1), 0.7),
      simtest::servo_cp(Vec3(0.001, 0, 0.01)),
      simtest::servo_cp(Vec3(nan, 0, 0)),   // refused: hold
      simtest::servo_cf(Vec3(0, 0, 1)),     // refused: hold
      simtest::blank_command(),
  };
  wire::PacketBytes bad = bytes_of(state(0, Vec3::Zero()));
  bad[50] ^= std::byte{1};
  // Another sender on this host (foreign: refused, warned once).
  devio::UdpLink stranger;
  std::string error;
  ASSERT_TRUE(stranger.open(devio::Endpoint{}, false, error)) << error;
  const devio::Endpoint plugin = fake.link.last_sender();
  rt::Counts total;
  uint32_t seq = 1;
  for (int k = 0; k < 2000; ++k) {
    const double t = 0.001 * k;
    // Bursts of traffic, bad packets and, between ticks 1000 and 1100,
    // silence (the plugin's watchdog trips and sends hold).
    if (k < 1000 || k > 1100) {
      fake.send(state(seq++, Vec3(0, 0, 0.01)));
      if (k % 7 == 0) fake.send(bad);
      if (k % 11 == 0) fake.send(state(seq - 1, Vec3::Zero()));  // repeated
      if (k % 13 == 0) stranger.send_to(plugin, bytes_of(state(seq + 1, Vec3::Zero())));
      if (k % 17 == 0) fake.send(state(seq + 5000, Vec3::Zero()));  // far ahead
      if (k == 1500) {
        // Behind, in sequence among themselves: the third is taken (a rebase).
        for (uint32_t b = 0; b < 3; ++b) fake.send(state(seq - 100 + b, Vec3::Zero()));
      }
    }
    rt::reset();
    {
      rt::ScopedArm arm;
      dev.read(t, s);
      dev.write(t, cmds[k % 5]);
    }
    total += rt::counts();
  }
  EXPECT_EQ(total.allocations, 0u);
  EXPECT_EQ(total.frees, 0u);
  if (rt::features().locks) {
    EXPECT_EQ(total.locks, 0u);
  }
  if (rt::features().throws) {
    EXPECT_EQ(total.throws, 0u);
  }
  const vfix_device_link_stats st = link_stats(dev);
  EXPECT_GE(st.silent_trips, 1u);
  EXPECT_GT(st.rejected[VFIX_REJECT_CHECKSUM], 0u);
  EXPECT_GT(st.rejected[VFIX_REJECT_FOREIGN_SENDER], 0u);
  EXPECT_GT(st.rejected[VFIX_REJECT_VALUE], 0u);
  EXPECT_GT(st.received, 1000u);
}

}  // namespace
}  // namespace vfix::slavetest
