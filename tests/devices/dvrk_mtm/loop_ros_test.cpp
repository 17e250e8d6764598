// `vfix run` with dvrk_mtm's ROS 1 link against a `vfix emulate mtm --ros`
// process and a rosmaster of the test's own: an arm in FAULT, cleared to
// DISABLED half a second later, is enabled and homed again over ROS by the
// run's own recovery (a stock streamer could not: its state_command reaches
// the arm as ''); and a master killed mid-session zeroes the arm, and the
// run reports the lost link.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <thread>

#include "emulator_process.hpp"
#include "run_vfix.hpp"
#include "support/ros_master.hpp"

namespace {

using vfix::mtmtest::RosMaster;

[[maybe_unused]] auto* const g_master_env =
    ::testing::AddGlobalTestEnvironment(new vfix::mtmtest::RosMasterEnvironment);

int device_faults(const std::string& out) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex("\"device_faults\": \\{\\s*\"master\": ([0-9]+)"))) return -1;
  return std::stoi(m[1]);
}

TEST(DvrkMtmLoopRos, AnArmInFaultIsEnabledAndHomedAgainOverRosWithoutARestart) {
  VFIX_NEED_ROS_MASTER();
  const int port = vfix::test::free_udp_port();
  ASSERT_GT(port, 0);
  // Unhomed at start: vfix enables and homes it, then again after the fault
  // (at 3 s: activation over ROS takes over a second under ASan).
  vfix::test::EmulatorProcess mtm("mtm --ros --fault-at 3.0 --fault-for 0.5 --peer 127.0.0.1:" +
                                  std::to_string(port));
  ASSERT_TRUE(mtm.started()) << mtm.output();
  const vfix::test::Result r = vfix::test::run(
      "run --master dvrk_mtm --set dvrk_mtm.port=" + std::to_string(port) +
      " --set dvrk_mtm.enable_link=ros --slave none --fixture wall --seconds 5 --no-rt --json");
  mtm.stop();
  const std::string emu = mtm.output();
  ASSERT_EQ(r.code, 0) << r.out << "\n" << emu;
  EXPECT_EQ(device_faults(r.out), 1) << r.out;
  EXPECT_EQ(vfix::test::json_number(r.out, "fault_force_max_N"), 0) << r.out;
  EXPECT_EQ(vfix::test::json_number(r.out, "recoveries"), 1) << r.out << "\n" << emu;
  EXPECT_NE(r.out.find("master dvrk_mtm: recovered at"), std::string::npos) << r.out;
  // Both times over ROS, and every command valid in the arm's state.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(emu, m, std::regex("state_command ([0-9]+) taken, ([0-9]+) refused"))) << emu;
  // enable, home at the start; enable after the fault (which leaves it homed).
  EXPECT_GE(std::stoi(m[1]), 3) << emu;
  EXPECT_EQ(m[2], "0") << emu;
}

TEST(DvrkMtmLoopRos, AMasterKilledMidSessionZeroesTheForceAndTheRunReportsTheLostLink) {
  VFIX_NEED_ROS_MASTER();
  const int port = vfix::test::free_udp_port();
  ASSERT_GT(port, 0);
  vfix::test::EmulatorProcess mtm("mtm --ros --peer 127.0.0.1:" + std::to_string(port));
  ASSERT_TRUE(mtm.started()) << mtm.output();
  // Killed a second after vfix enabled and homed the arm (the emulator
  // prints each change of its state), so that the session is under way
  // however slow the start (ASan).
  std::thread killer([&mtm] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (mtm.output().find("MTMR ENABLED, homed at") == std::string::npos &&
           std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::seconds(1));
    RosMaster::get().kill_now();
  });
  const vfix::test::Result r = vfix::test::run(
      "run --master dvrk_mtm --set dvrk_mtm.port=" + std::to_string(port) +
      " --set dvrk_mtm.enable_link=ros --set dvrk_mtm.pedal_link=ros --set dvrk_mtm.connect_timeout=0.5s"
      " --slave none --fixture wall --seconds 6 --no-rt --json");
  killer.join();
  mtm.stop();
  ASSERT_EQ(r.code, 0) << r.out << "\n" << mtm.output();
  EXPECT_NE(r.out.find("link 2 (ROS 1) lost: the master at"), std::string::npos) << r.out;
  EXPECT_EQ(device_faults(r.out), 1) << r.out;
  EXPECT_GT(vfix::test::json_number(r.out, "fault_ticks"), 100) << r.out;
  EXPECT_EQ(vfix::test::json_number(r.out, "fault_force_max_N"), 0) << r.out;
  // The master stays away: no recovery, and the attempts name it.
  EXPECT_EQ(vfix::test::json_number(r.out, "recoveries"), 0) << r.out;
  EXPECT_NE(r.out.find("no ROS master answers at"), std::string::npos) << r.out;
}

}  // namespace
