// What a stock sawSocketStreamer cannot carry, over the dVRK's ROS 1
// bridge: enabling and homing (enable_link "ros": crtk_msgs/StringStamped
// on /<arm>/state_command, watched on operating_state), the console's
// pedals (pedal_link "ros": sensor_msgs/Joy), and what happens when the
// ROS master goes away mid-session. Against a rosmaster of the test's own
// and the MTM emulator speaking the bridge's topics in-process. Skipped
// only when rosmaster is not installed.
#include "../log_capture.hpp"
#include "mtm_rig.hpp"
#include "support/ros_master.hpp"

#if VFIX_TEST_RTGUARD
#include "core/rt_guard.hpp"
#endif

#include <gtest/gtest.h>

#include <csignal>

namespace vfix::mtmtest {
namespace {

// The master's environment is registered once per binary, by ros_link_test.cpp.

using devio::OperatingState;

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// A freshly powered arm: DISABLED, not homed (the rig's default is one the
// operator enabled and homed at the console).
RigArm unhomed() { return RigArm({}, false); }

bool open_ros(Rig& rig) {
  std::string why;
  emulate::MtmRosOptions o;
  o.connect_timeout = 5.0;
  const bool ok = rig.emu().open_ros(o, why);
  EXPECT_TRUE(ok) << why;
  return ok;
}

TEST(DvrkMtmRosConsole, EnableLinkRosEnablesAndHomesADisabledArmOverRosOnly) {
  VFIX_NEED_ROS_MASTER();
  LogCapture log;
  Rig rig(unhomed(), [](simtest::Values& v) {
    v.set("enable_link", std::string("ros")).set("connect_timeout", 5.0).set("enable_timeout", 10.0);
  }, 0, &log);
  ASSERT_TRUE(open_ros(rig));
  ASSERT_EQ(rig.emu().operating_state().state, OperatingState::kDisabled);
  ASSERT_FALSE(rig.emu().operating_state().is_homed);
  std::string why;
  ASSERT_EQ(rig.configure(&why), 0) << why;
  ASSERT_EQ(rig.activate(&why), 0) << why;
  const devio::OperatingStateMessage s = rig.emu().operating_state();
  EXPECT_EQ(s.state, OperatingState::kEnabled);
  EXPECT_TRUE(s.is_homed);
  EXPECT_FALSE(s.is_busy);
  const emulate::MtmEmulatorCounters c = rig.emu().counters();
  // enable, then home: in the order prmOperatingState allows, so that the
  // arm refused none of them; and nothing over the streamer.
  EXPECT_GE(c.ros_state_commands, 2u);
  EXPECT_EQ(c.ros_state_commands_refused, 0u);
  EXPECT_EQ(c.streamer_state_commands, 0u);
  EXPECT_GE(c.ros_operating_states, 2u);
  EXPECT_FALSE(log.find("enabling and homing it on /MTMR/state_command").empty()) << log.all();
  // activate ends with a zero impedance.
  EXPECT_TRUE(rig.until_impedance(devio::zero_impedance(), 2.0));
}

TEST(DvrkMtmRosConsole, HomeFalseRefusesAnUnhomedArmAtOnce) {
  VFIX_NEED_ROS_MASTER();
  Rig rig(unhomed(), [](simtest::Values& v) {
    v.set("enable_link", std::string("ros")).set("connect_timeout", 5.0).set("home", false);
  });
  ASSERT_TRUE(open_ros(rig));
  std::string why;
  ASSERT_EQ(rig.configure(&why), 0) << why;
  const double t0 = steady_s();
  EXPECT_NE(rig.activate(&why), 0);
  EXPECT_LT(steady_s() - t0, 2.0) << "refused at once, not after enable_timeout";
  EXPECT_NE(why.find("not homed"), std::string::npos) << why;
  EXPECT_EQ(rig.emu().counters().ros_state_commands, 0u);
}

TEST(DvrkMtmRosConsole, NobodyOnStateCommandIsAClearActivateError) {
  VFIX_NEED_ROS_MASTER();
  // The emulator speaks no ROS: the console's bridge is not running.
  Rig rig(unhomed(), [](simtest::Values& v) {
    v.set("enable_link", std::string("ros")).set("connect_timeout", 5.0).set("enable_timeout", 0.5);
  });
  std::string why;
  ASSERT_EQ(rig.configure(&why), 0) << why;
  EXPECT_NE(rig.activate(&why), 0);
  EXPECT_NE(why.find("nothing subscribes to /MTMR/state_command"), std::string::npos) << why;
  EXPECT_NE(why.find("dvrk_console_json"), std::string::npos) << why;
  EXPECT_EQ(rig.emu().operating_state().state, OperatingState::kDisabled);
}

TEST(DvrkMtmRosConsole, AnUnknownEnableOrPedalLinkIsRefusedWithTheChoices) {
  for (const char* p : {"enable_link", "pedal_link"}) {
    simtest::Library lib(dvrk_mtm_path());
    simtest::Values v(lib.descriptor());
    v.set(p, std::string("udp"));
    char error[512] = {0};
    EXPECT_EQ(lib.factory().create_plugin(&lib.factory(), 0, nullptr, v.data(), error, sizeof error), nullptr)
        << p;
    EXPECT_NE(std::string(error).find(std::string(p) + ": 'udp': expected"), std::string::npos) << error;
  }
}

// Wait until every pedal topic has the plugin as a subscriber.
bool pedals_connected(Rig& rig) {
  const double until = steady_s() + 10.0;
  for (const char* p : {"clutch", "coag", "camera", "bicoag", "operator"})
    while (rig.emu().ros_button_subscribers(p) == 0) {
      if (steady_s() > until) {
        ADD_FAILURE() << "the plugin never subscribed to the " << p << " topic";
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  return true;
}

Rig pedal_rig() {
  return Rig({}, [](simtest::Values& v) {
    v.set("enable_link", std::string("ros")).set("pedal_link", std::string("ros")).set("connect_timeout", 5.0);
  });
}

TEST(DvrkMtmRosConsole, PedalsPublishedAsTheConsoleDoesSetAndClearTheirBits) {
  VFIX_NEED_ROS_MASTER();
  Rig rig = pedal_rig();
  ASSERT_TRUE(open_ros(rig));
  rig.start();
  ASSERT_TRUE(pedals_connected(rig));
  const struct {
    const char* pedal;
    uint32_t bit;
  } pedals[] = {{"clutch", VFIX_BUTTON_CLUTCH},
                {"coag", VFIX_BUTTON_COAG},
                {"camera", VFIX_BUTTON_CAMERA},
                {"bicoag", VFIX_BUTTON_BICOAG},
                {"operator", VFIX_BUTTON_OPERATOR}};
  for (const auto& p : pedals) {
    rig.emu().press(p.pedal, true);
    EXPECT_TRUE(rig.loop(3.0, [&](const vfix_device_state& s) { return s.buttons == p.bit; })) << p.pedal;
    rig.emu().press(p.pedal, false);
    EXPECT_TRUE(rig.loop(3.0, [&](const vfix_device_state& s) { return s.buttons == 0; })) << p.pedal;
  }
  // Two at once.
  rig.emu().press("clutch", true);
  rig.emu().press("coag", true);
  EXPECT_TRUE(rig.loop(3.0, [&](const vfix_device_state& s) {
    return s.buttons == (VFIX_BUTTON_CLUTCH | VFIX_BUTTON_COAG);
  }));
}

TEST(DvrkMtmRosConsole, ATapBetweenTwoReadsIsSeenOnce) {
  VFIX_NEED_ROS_MASTER();
  Rig rig = pedal_rig();
  ASSERT_TRUE(open_ros(rig));
  rig.start();
  ASSERT_TRUE(pedals_connected(rig));
  vfix_device_state s = simtest::blank_state();
  ASSERT_EQ(rig.dev().read(rig.now(), s), VFIX_RW_OK);
  ASSERT_EQ(s.buttons, 0u);
  rig.emu().press("coag", true);
  rig.emu().press("coag", false);
  // Both messages arrive well within this (loopback TCP).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(rig.dev().read(rig.now(), s), VFIX_RW_OK);
  EXPECT_EQ(s.buttons, VFIX_BUTTON_COAG) << "the press was lost";
  ASSERT_EQ(rig.dev().read(rig.now(), s), VFIX_RW_OK);
  EXPECT_EQ(s.buttons, 0u) << "the tap is reported once, then the pedal is up";
}

// The master dies (SIGKILL: its socket closes at once) while the arm
// renders a stiff element: the plugin can no longer see the pedals or the
// operator, so it zeroes the arm within the watchdog and faults; the
// engine's recovery then fails to configure, naming the master.
TEST(DvrkMtmRosConsole, TheMasterKilledMidSessionZeroesTheArmWithinTheWatchdog) {
  VFIX_NEED_ROS_MASTER();
  LogCapture log;
  const double watchdog = 0.030;
  Rig rig({}, [&](simtest::Values& v) {
    v.set("enable_link", std::string("ros")).set("pedal_link", std::string("ros")).set("connect_timeout", 1.0)
        .set("watchdog", watchdog);
  }, 0, &log);
  ASSERT_TRUE(open_ros(rig));
  rig.start();
  const vfix_vf_element el = spring_at(rig.emu().position() + Vec3(0, 0, 0.004), 300);
  const devio::CartesianImpedance ci = devio::impedance_from_element(el);
  ASSERT_TRUE(rig.until_impedance(ci, 3.0, [&](const vfix_device_state&) { return servo_ci({el}, Vec3::Zero()); }));
  ASSERT_FALSE(rig.emu().impedance() == devio::zero_impedance());
  const int64_t killed = now_ns();
  RosMaster::get().kill_now();
  vfix_device_state s = simtest::blank_state();
  int32_t st = VFIX_RW_OK;
  const double until = rig.now() + 3.0;
  while (rig.now() < until) {
    const double t = rig.now();
    st = rig.dev().read(t, s);
    if (st == VFIX_RW_FAULT) break;
    rig.dev().write(t, servo_ci({el}, Vec3::Zero()));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(st, VFIX_RW_FAULT) << "read never reported the lost link";
  // The arm took the zero: give the datagram a moment to land.
  const double wait_until = rig.now() + 1.0;
  while (!(rig.emu().impedance() == devio::zero_impedance()) && rig.now() < wait_until)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(rig.emu().impedance() == devio::zero_impedance());
  const double delay = static_cast<double>(rig.emu().zero_since_ns() - killed) * 1e-9;
  std::printf("the arm was zeroed %.1f ms after the master was killed (watchdog %.0f ms)\n", delay * 1e3,
              watchdog * 1e3);
  EXPECT_GT(delay, 0.0);
  // The health check runs every watchdog/3; twice the watchdog leaves room
  // for a loaded machine without hiding a check that never runs.
  EXPECT_LT(delay, 2 * watchdog);
  EXPECT_FALSE(log.find("link 2 (ROS 1) lost: the master at").empty()) << log.all();
  // It stays faulted, and the recovery's configure names the master.
  EXPECT_EQ(rig.dev().read(rig.now(), s), VFIX_RW_FAULT);
  char error[512] = {0};
  // What the engine does with a faulted device: on_error (back to
  // unconfigured), then configure again.
  EXPECT_EQ(rig.dev().api().on_error(rig.dev().get(), error, sizeof error), 0) << error;
  std::string why;
  EXPECT_NE(rig.configure(&why), 0);
  EXPECT_NE(why.find("no ROS master answers at"), std::string::npos) << why;
}

#if VFIX_TEST_RTGUARD
// The pedals' bits and the link's health are atomics the haptic thread
// only loads: read and write stay free of allocation and locks while the
// console presses pedals and the receiver thread takes them.
TEST(DvrkMtmRosConsole, ReadAndWriteNeitherAllocateNorLockWithPedalsOverRos) {
  VFIX_NEED_ROS_MASTER();
  ASSERT_TRUE(rt::available()) << "the test links the interposer; counting must work";
  Rig rig = pedal_rig();
  ASSERT_TRUE(open_ros(rig));
  rig.start();
  ASSERT_TRUE(pedals_connected(rig));
  const vfix_vf_element el = spring_at(rig.emu().position(), 150);
  const vfix_device_command exact = servo_ci({el}, Vec3::Zero());
  vfix_device_state s = simtest::blank_state();
  uint32_t seen = 0;
  std::atomic<bool> pressing{true};
  std::thread console([&] {
    for (int i = 0; pressing.load(); ++i) {
      rig.emu().press("clutch", i % 2 == 0);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  rt::reset();
  for (int i = 0; i < 2000; ++i) {
    const double t = rig.now();
    {
      rt::ScopedArm armed;
      rig.dev().read(t, s);
      rig.dev().write(t, exact);
    }
    seen |= s.buttons;
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  pressing.store(false);
  console.join();
  const rt::Counts counts = rt::counts();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.frees, 0u);
  if (rt::features().locks) {
    EXPECT_EQ(counts.locks, 0u);
  }
  EXPECT_EQ(seen, VFIX_BUTTON_CLUTCH) << "the presses were not seen during the run";
}
#endif

}  // namespace
}  // namespace vfix::mtmtest
