// dvrk_mtm's link 2: the force stream as WrenchStamped on ROS 1
// /<arm>/body/servo_cf (force_link "ros"), against a rosmaster of the
// test's own and the MTM emulator taking the topic as the dVRK's bridge
// does (in-process, and as a `vfix emulate mtm --ros` child for the TCP
// wire). Skipped only when rosmaster is not installed.
#include "mtm_rig.hpp"
#include "support/ros_master.hpp"
#include "ros_probe.hpp"

#if VFIX_TEST_RTGUARD
#include "core/rt_guard.hpp"
#endif

#include <gtest/gtest.h>

#include <fcntl.h>
#include <regex>

namespace vfix::mtmtest {
namespace {

[[maybe_unused]] auto* const g_master_env = ::testing::AddGlobalTestEnvironment(new RosMasterEnvironment);

using devio::CartesianImpedance;
using emulate::MtmControl;

// Enabled over ROS too: a stock streamer cannot (ros_console_test.cpp), so
// every test here also enables and homes the arm on /<arm>/state_command.
void ros_params(simtest::Values& v) {
  v.set("force_link", std::string("ros")).set("enable_link", std::string("ros")).set("connect_timeout", 5.0);
}

// A rig whose emulator also takes the arm's ROS topics; configured,
// activated, and with the emulator subscribed to the plugin's publisher.
struct RosRig {
  // A freshly powered arm, which activate enables and homes over ROS.
  explicit RosRig(std::function<void(simtest::Values&)> extra = nullptr)
      : rig(RigArm({}, false), [extra](simtest::Values& v) {
          ros_params(v);
          if (extra) extra(v);
        }) {}
  bool start() {
    std::string why;
    emulate::MtmRosOptions o;
    o.connect_timeout = 5.0;
    if (!rig.emu().open_ros(o, why)) {
      ADD_FAILURE() << why;
      return false;
    }
    if (rig.configure(&why) != 0) {
      ADD_FAILURE() << why;
      return false;
    }
    if (rig.activate(&why) != 0) {
      ADD_FAILURE() << why;
      return false;
    }
    const double until = steady_s() + 10.0;
    while (rig.emu().ros_publishers() == 0 && steady_s() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_GT(rig.emu().ros_publishers(), 0u) << "the emulator never connected to the plugin's publisher";
    return rig.emu().ros_publishers() > 0;
  }
  // Loop with cmd until the emulator's wrench is near f (and in wrench mode).
  bool until_wrench(const Vec3& f, double timeout,
                    const std::function<vfix_device_command(const vfix_device_state&)>& cmd = nullptr) {
    return rig.loop(timeout, [&](const vfix_device_state&) {
      return rig.emu().control() == MtmControl::kWrench && (rig.emu().wrench() - f).norm() < 1e-9;
    }, cmd);
  }
  Rig rig;
};

TEST(DvrkMtmRos, TwoElementsGoOutAsAWrenchOnRosAndTheArmAppliesIt) {
  VFIX_NEED_ROS_MASTER();
  RosRig r;
  ASSERT_TRUE(r.start());
  const Vec3 p0 = r.rig.emu().position();
  const vfix_vf_element a = spring_at(p0, 100), b = spring_at(p0, 50);
  ASSERT_TRUE(r.until_wrench(Vec3(1, -0.5, 2), 5.0, [&](const vfix_device_state&) {
    return servo_ci({a, b}, Vec3(1, -0.5, 2));
  }));
  // Link 1 did not carry it: the arm's impedance is still activate's zero.
  EXPECT_TRUE(r.rig.emu().impedance() == devio::zero_impedance());
  r.rig.run(0.05, [&](const vfix_device_state&) { return servo_ci({a, b}, Vec3(1, -0.5, 2)); });
  EXPECT_NEAR((r.rig.emu().applied_force() - Vec3(1, -0.5, 2)).norm(), 0.0, 1e-9);
  EXPECT_TRUE(r.rig.emu().cf_orientation_absolute());
  EXPECT_GE(r.rig.emu().counters().cf_flags, 1u);
  const vfix_device_link_stats st = r.rig.stats();
  EXPECT_GT(st.fallbacks, 0u);
  EXPECT_NEAR(st.last_force, Vec3(1, -0.5, 2).norm(), 1e-9);
  EXPECT_GT(r.rig.emu().counters().servo_cf, 10u);
  // Every wrench published reached a subscriber, and the link counts them.
  EXPECT_GE(st.sent, r.rig.emu().counters().servo_cf);
}

TEST(DvrkMtmRos, ASaturatedForceGoesOutAtMaxForce) {
  VFIX_NEED_ROS_MASTER();
  RosRig r;
  ASSERT_TRUE(r.start());
  const vfix_vf_element stiff = spring_at(r.rig.emu().position() + Vec3(0, 0, 0.1), 1000);
  r.rig.emu().reset_max_force();
  ASSERT_TRUE(r.until_wrench(Vec3(0, 0, 5), 5.0, [&](const vfix_device_state&) {
    return servo_ci({stiff}, Vec3(0, 0, 100));
  }));
  ASSERT_TRUE(r.until_wrench(Vec3(0, 3, -4), 5.0, [&](const vfix_device_state&) {
    return simtest::servo_cf(Vec3(0, 30, -40));
  }));
  EXPECT_LE(r.rig.emu().max_applied_force(), 5.0 + 1e-9);
  EXPECT_NEAR(r.rig.stats().last_force, 5.0, 1e-9);
}

TEST(DvrkMtmRos, OneExactElementStillGoesOverLinkOneAndTakesTheArmBack) {
  VFIX_NEED_ROS_MASTER();
  RosRig r;
  ASSERT_TRUE(r.start());
  const Vec3 p0 = r.rig.emu().position();
  const vfix_vf_element a = spring_at(p0, 100), b = spring_at(p0, 50);
  ASSERT_TRUE(r.until_wrench(Vec3(0, 0, 1), 5.0, [&](const vfix_device_state&) {
    return servo_ci({a, b}, Vec3(0, 0, 1));
  }));
  const vfix_vf_element el = spring_at(p0 + Vec3(0, 0, 0.002), 200);
  const CartesianImpedance ci = devio::impedance_from_element(el);
  const auto exact = [&](const vfix_device_state&) { return servo_ci({el}, Vec3::Zero()); };
  ASSERT_TRUE(r.rig.loop(5.0, [&](const vfix_device_state&) {
    return r.rig.emu().control() == MtmControl::kImpedance && r.rig.emu().impedance() == ci;
  }, exact));
  // And it stays there: no late wrench takes the arm back to effort mode.
  r.rig.run(0.2, exact);
  EXPECT_EQ(r.rig.emu().control(), MtmControl::kImpedance);
  EXPECT_TRUE(r.rig.emu().impedance() == ci);
}

// The arm holds a wrench from the stream: f.
void streaming(RosRig& r, const Vec3& f) {
  const vfix_vf_element a = spring_at(r.rig.emu().position(), 100);
  ASSERT_TRUE(r.until_wrench(f, 5.0, [&](const vfix_device_state&) { return servo_ci({a, a}, f); }));
  ASSERT_GT(r.rig.stats().last_force, 0.0);
}

// Zero on the arm whatever its mode, and zero on ROS (the link that
// carried the last force).
bool arm_zeroed(RosRig& r, double timeout,
                const std::function<vfix_device_command(const vfix_device_state&)>& cmd = nullptr) {
  return r.rig.loop(timeout, [&](const vfix_device_state&) {
    return r.rig.emu().wrench().norm() == 0.0 && r.rig.emu().applied_force().norm() == 0.0;
  }, cmd);
}

TEST(DvrkMtmRos, CommandNonePutsAZeroWrenchOnRos) {
  VFIX_NEED_ROS_MASTER();
  RosRig r;
  ASSERT_TRUE(r.start());
  streaming(r, Vec3(0.5, 0, 2));
  EXPECT_TRUE(arm_zeroed(r, 5.0, [](const vfix_device_state&) { return simtest::blank_command(); }));
  EXPECT_EQ(r.rig.stats().last_force, 0.0);
}

TEST(DvrkMtmRos, DeactivatePutsAZeroWrenchOnRos) {
  VFIX_NEED_ROS_MASTER();
  RosRig r;
  ASSERT_TRUE(r.start());
  streaming(r, Vec3(-1, 1, 1));
  ASSERT_EQ(r.rig.dev().api().deactivate(r.rig.dev().get()), 0);
  EXPECT_TRUE(arm_zeroed(r, 5.0));
  EXPECT_EQ(r.rig.stats().last_force, 0.0);
  // Link 1's zero impedance went out too.
  EXPECT_TRUE(r.rig.emu().impedance() == devio::zero_impedance());
}

TEST(DvrkMtmRos, NoWritesPastTheWatchdogPutAZeroWrenchOnRos) {
  VFIX_NEED_ROS_MASTER();
  RosRig r;
  ASSERT_TRUE(r.start());
  streaming(r, Vec3(0, 2, 0));
  // The engine stalls: reads only.
  EXPECT_TRUE(arm_zeroed(r, 5.0));
  const vfix_device_link_stats st = r.rig.stats();
  EXPECT_GE(st.silent_trips, 1u);
  EXPECT_EQ(st.last_force, 0.0);
  // Writes resume: the stream comes back.
  streaming(r, Vec3(0, 2, 0));
}

TEST(DvrkMtmRos, DestroyPutsAZeroWrenchOnRos) {
  VFIX_NEED_ROS_MASTER();
  RosRig r;
  ASSERT_TRUE(r.start());
  streaming(r, Vec3(1, 1, 1));
  r.rig.destroy();
  const double until = steady_s() + 5.0;
  while (r.rig.emu().applied_force().norm() != 0.0 && steady_s() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(r.rig.emu().wrench().norm(), 0.0);
  EXPECT_EQ(r.rig.emu().applied_force().norm(), 0.0);
}

TEST(DvrkMtmRos, AMissingMasterIsAClearConfigureError) {
  VFIX_NEED_ROS_MASTER();
  const std::string uri = RosMaster::get().uri();
  RosMaster::get().stop();
  {
    Rig rig({}, [](simtest::Values& v) { v.set("force_link", std::string("ros")).set("connect_timeout", 0.3); });
    std::string why;
    EXPECT_NE(rig.configure(&why), 0);
    EXPECT_NE(why.find("no ROS master answers at " + uri), std::string::npos) << why;
    EXPECT_NE(why.find("force_link"), std::string::npos) << why;
  }
  std::string why;
  ASSERT_TRUE(RosMaster::get().start(why)) << why;
}

TEST(DvrkMtmRos, AnUnknownForceLinkIsRefusedWithTheChoices) {
  simtest::Library lib(dvrk_mtm_path());
  simtest::Values v(lib.descriptor());
  v.set("force_link", std::string("igtl"));
  char error[512] = {0};
  EXPECT_EQ(lib.factory().create_plugin(&lib.factory(), 0, nullptr, v.data(), error, sizeof error),
            nullptr);
  EXPECT_NE(std::string(error).find("force_link"), std::string::npos) << error;
  EXPECT_NE(std::string(error).find("\"ros\""), std::string::npos) << error;
}

#if VFIX_TEST_RTGUARD
TEST(DvrkMtmRos, ReadAndWriteNeitherAllocateNorLockOnTheRosStream) {
  VFIX_NEED_ROS_MASTER();
  ASSERT_TRUE(rt::available()) << "the test links the interposer; counting must work";
  RosRig r;
  ASSERT_TRUE(r.start());
  const vfix_vf_element el = spring_at(r.rig.emu().position(), 150);
  const vfix_device_command exact = servo_ci({el}, Vec3::Zero());
  const vfix_device_command two = servo_ci({el, el}, Vec3(1, 2, 3));
  const vfix_device_command cf = simtest::servo_cf(Vec3(0, 0, 30));
  const vfix_device_command none = simtest::blank_command();
  vfix_device_state s = simtest::blank_state();
  rt::reset();
  for (int i = 0; i < 3000; ++i) {
    const double t = r.rig.now();
    // Runs of each kind, so that the stream, the switch back to link 1 and
    // the zeros on both links all happen.
    const int k = (i / 50) % 4;
    const vfix_device_command& c = k == 0 ? two : k == 1 ? exact : k == 2 ? cf : none;
    {
      rt::ScopedArm armed;
      r.rig.dev().read(t, s);
      r.rig.dev().write(t, c);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  const rt::Counts counts = rt::counts();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.frees, 0u);
  if (rt::features().locks) {
    EXPECT_EQ(counts.locks, 0u);
  }
  if (rt::features().throws) {
    EXPECT_EQ(counts.throws, 0u);
  }
  EXPECT_GT(r.rig.emu().counters().servo_cf, 0u);
  EXPECT_GT(r.rig.stats().sent, 0u);
}
#endif

// The TCP wire: `vfix emulate mtm --ros` as a child process, on both links.
#ifdef VFIX_EXE
TEST(DvrkMtmRos, TheWrenchCrossesTheWireToAnEmulatorProcess) {
  VFIX_NEED_ROS_MASTER();
  const uint16_t port = free_port();
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const std::string peer = "127.0.0.1:" + std::to_string(port);
  const pid_t child = fork();
  if (child == 0) {
    dup2(out[1], 1);
    close(out[0]);
    execl(VFIX_EXE, "vfix", "emulate", "mtm", "--ros", "--homed", "--peer", peer.c_str(), "--duration", "60",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(child, 0);
  close(out[1]);
  simtest::Library lib(dvrk_mtm_path());
  simtest::Values v(lib.descriptor());
  v.set("port", static_cast<double>(port)).set("connect_timeout", 10.0);
  ros_params(v);
  v.set("connect_timeout", 10.0);
  int status = 0;
  {
    simtest::Device dev(lib, v);
    char error[512] = {0};
    ASSERT_EQ(dev.api().configure(dev.get(), error, sizeof error), 0) << error;
    ASSERT_EQ(dev.api().activate(dev.get(), error, sizeof error), 0) << error;
    vfix_device_state s = simtest::blank_state();
    const double t0 = steady_s();
    const auto tick = [&](const vfix_device_command& c) {
      const double t = steady_s() - t0;
      dev.read(t, s);
      dev.write(t, c);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    };
    const vfix_device_command cf = simtest::servo_cf(Vec3(0, 0, -30));
    // Until the child's subscriber is connected and has taken wrenches.
    vfix_device_link_stats st{};
    st.struct_size = sizeof st;
    const double until = steady_s() + 20.0;
    uint64_t sent0 = 0;
    while (steady_s() < until) {
      tick(cf);
      dev.api().get_link_stats(dev.get(), &st);
      if (sent0 == 0 && st.sent > 0) sent0 = st.sent;
      // 500 published; the child must take over 300 of them: the first
      // few go out before its subscription's TCP connection is up (roscpp
      // publishes to no one then), and a loaded machine widens that gap.
      if (sent0 > 0 && st.sent > sent0 + 500) break;
    }
    ASSERT_GT(st.sent, sent0 + 500) << "the child never subscribed";
    const NodelayCount nd = tcpros_publisher_sockets();
    EXPECT_GE(nd.with, 1) << "no TCPROS publisher socket with TCP_NODELAY";
    EXPECT_EQ(nd.without, 0) << "a TCPROS publisher socket without TCP_NODELAY";
    ASSERT_EQ(dev.api().deactivate(dev.get()), 0);
  }
  kill(child, SIGINT);
  const double until = steady_s() + 10.0;
  while (waitpid(child, &status, WNOHANG) != child) {
    if (steady_s() > until) {
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = read(out[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(n));
  close(out[0]);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("servo_cf ([0-9]+)"))) << text;
  EXPECT_GT(std::stoull(m[1]), 300u) << text;
  ASSERT_TRUE(std::regex_search(text, m, std::regex("max force ([0-9.]+) N"))) << text;
  EXPECT_NEAR(std::stod(m[1]), 5.0, 1e-3) << text;
}
#endif

}  // namespace
}  // namespace vfix::mtmtest
