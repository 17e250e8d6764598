// Every fault of the link, each rejected and counted, none crashing, none
// giving a force above max_force at the emulated arm: loss, malformed
// JSON, oversize datagrams, NaN and out-of-range values, stale and repeated
// samples (the arm's Timestamp orders them), a foreign sender.
#include "mtm_rig.hpp"

#include "devio/streamer_json_writer.hpp"

#include <gtest/gtest.h>

namespace vfix::mtmtest {
namespace {

using devio::CartesianImpedance;

// The arm held by a spring at where it is, with the engine's 5 N limit.
struct Holding {
  vfix_vf_element el;
  CartesianImpedance ci;
};
Holding hold(Rig& rig) {
  Holding h{spring_at(rig.emu().position(), 150), {}};
  h.ci = devio::impedance_from_element(h.el);
  return h;
}

uint64_t rejected(const vfix_device_link_stats& s, vfix_link_reject r) { return s.rejected[r]; }

TEST(DvrkMtmFaults, HalfTheDatagramsLostBothWays) {
  Rig rig;
  rig.start();
  const Holding h = hold(rig);
  const auto cmd = [&](const vfix_device_state&) { return servo_ci({h.el}, Vec3::Zero()); };
  rig.emu().set_loss(0.5);
  // The element gets through (it is resent: UDP lost the first copies).
  EXPECT_TRUE(rig.until_impedance(h.ci, 5.0, cmd));
  rig.run(0.5, cmd);
  // States keep coming; the 30 ms watchdog may trip on a long gap, and
  // the element always comes back.
  EXPECT_TRUE(rig.until_impedance(h.ci, 5.0, cmd));
  EXPECT_GT(rig.emu().counters().lost, 50u);
  // Stop: zero, repeated, gets through half the loss.
  ASSERT_EQ(rig.dev().api().deactivate(rig.dev().get()), 0);
  rig.emu().set_loss(0.0);
  EXPECT_LE(rig.emu().max_applied_force(), 5.0);
}

TEST(DvrkMtmFaults, MalformedOversizeNanAndOutOfRangeAreRefusedAndCounted) {
  Rig rig;
  rig.start();
  const Holding h = hold(rig);
  const auto cmd = [&](const vfix_device_state&) { return servo_ci({h.el}, Vec3::Zero()); };
  ASSERT_TRUE(rig.until_impedance(h.ci, 3.0, cmd));
  rig.emu().corrupt_next(5);
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state&) { return rejected(rig.stats(), VFIX_REJECT_MALFORMED) >= 5; }, cmd));
  rig.emu().oversize_next(3);
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state&) { return rejected(rig.stats(), VFIX_REJECT_OVERSIZE) >= 3; }, cmd));
  rig.emu().nan_next(3);
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state&) { return rejected(rig.stats(), VFIX_REJECT_VALUE) >= 3; }, cmd));
  rig.emu().out_of_range_next(3);
  bool saw_far = false;
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state& s) {
    saw_far = saw_far || std::fabs(s.p_WT[0]) > 1.0 || !std::isfinite(s.p_WT[0]);
    return rejected(rig.stats(), VFIX_REJECT_VALUE) >= 6;
  }, cmd));
  EXPECT_FALSE(saw_far);
  // The link still works and the arm still holds the element.
  rig.run(0.1, cmd);
  EXPECT_TRUE(rig.emu().impedance() == h.ci);
  EXPECT_LE(rig.emu().max_applied_force(), 5.0);
}

TEST(DvrkMtmFaults, StaleAndRepeatedSamplesAreRefusedAndCounted) {
  Rig rig;
  rig.start();
  const Holding h = hold(rig);
  const auto cmd = [&](const vfix_device_state&) { return servo_ci({h.el}, Vec3::Zero()); };
  ASSERT_TRUE(rig.until_impedance(h.ci, 3.0, cmd));
  // Each carries the arm 10 cm off where it is: taking one would show.
  bool jumped = false;
  const auto watch = [&](const vfix_device_state& s, uint64_t want) {
    jumped = jumped || std::fabs(s.p_WT[0] - rig.emu().position().x()) > 0.05;
    return rejected(rig.stats(), VFIX_REJECT_SEQUENCE) >= want;
  };
  rig.emu().stale_next(4);
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state& s) { return watch(s, 4); }, cmd));
  rig.emu().repeat_next(4);
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state& s) { return watch(s, 8); }, cmd));
  EXPECT_FALSE(jumped);
  rig.run(0.1, cmd);
  EXPECT_TRUE(rig.emu().impedance() == h.ci);
  EXPECT_LE(rig.emu().max_applied_force(), 5.0);
}

TEST(DvrkMtmFaults, AForeignSenderIsRefusedAndCounted) {
  Rig rig;
  rig.start();
  const Holding h = hold(rig);
  const auto cmd = [&](const vfix_device_state&) { return servo_ci({h.el}, Vec3::Zero()); };
  ASSERT_TRUE(rig.until_impedance(h.ci, 3.0, cmd));
  // Another host (127.0.0.2 is loopback too, but not the streamer's
  // address) sends a perfectly good measured_cp far away.
  devio::UdpLink intruder;
  std::string error;
  ASSERT_TRUE(intruder.open(devio::Endpoint{0x7f000002u, 0}, false, error)) << error;
  devio::PoseMessage pose;
  pose.p[0] = 0.5;
  pose.valid = true;
  char buf[devio::kMaxDatagram + 1];
  const std::size_t n = devio::write_measured_cp(pose, "MTMR", "MTMR_base", std::span<char>(buf, sizeof buf));
  bool moved = false;
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state& s) {
    intruder.send_to(devio::Endpoint{0x7f000001u, rig.port()}, std::as_bytes(std::span<const char>(buf, n)));
    moved = moved || std::fabs(s.p_WT[0] - 0.5) < 1e-6;
    return rejected(rig.stats(), VFIX_REJECT_FOREIGN_SENDER) >= 5;
  }, cmd));
  EXPECT_FALSE(moved);
  EXPECT_TRUE(rig.emu().impedance() == h.ci);
  EXPECT_LE(rig.emu().max_applied_force(), 5.0);
}

TEST(DvrkMtmFaults, AHandPushingIntoTheSpringNeverGetsMoreThanMaxForce) {
  // The hand drives the handle 4 cm into a stiff wall: the exact element
  // would pass 5 N, so the plugin hands over to the saturated stream.
  emulate::MtmEmulatorOptions o;
  o.arm_params.hand.trajectory.kind = sim::TrajectoryKind::kLine;
  o.arm_params.hand.trajectory.point_a = Vec3(0, 0, 0);
  o.arm_params.hand.trajectory.point_b = Vec3(0, 0, -0.05);
  // 2.5 cm/s: a loaded test machine's late tick (10 ms) adds 0.25 N to the
  // spring before the plugin hands over, well inside the 1 N headroom.
  o.arm_params.hand.trajectory.period = 4.0;
  o.arm_params.hand.delay = 0.0;
  Rig rig(o);
  rig.start();
  vfix_vf_element wall{};
  store_identity(wall.R_WC);
  wall.k_neg[2] = 1000;  // below z = 0
  const auto cmd = [&](const vfix_device_state& s) {
    // The engine's own render of the wall, saturated as the engine does.
    Vec3 f(0, 0, s.p_WT[2] < 0 ? -1000 * s.p_WT[2] : 0.0);
    if (f.norm() > 5.0) f *= 5.0 / f.norm();
    return servo_ci({wall}, f);
  };
  rig.emu().reset_max_force();
  rig.run(1.5, cmd);
  EXPECT_GT(rig.stats().fallbacks, 0u);
  // The exact element is used only within 80 % of the limit; the arm at
  // 1.5 kHz and the loop at 1 kHz leave a little overshoot at the switch.
  EXPECT_LE(rig.emu().max_applied_force(), 5.0);
}

}  // namespace
}  // namespace vfix::mtmtest
