// The error state against `vfix emulate mtm` (a process) whose arm goes to
// operating_state FAULT mid-session and is cleared half a second later (as
// the console's operator would, to DISABLED): the run, never restarted,
// reports the master's fault, the zero force meanwhile, and its recovery
// (dvrk_mtm's on_error and cleanup close the links, configure opens them,
// and activate waits until the operator has pressed Power On, then Home,
// at the console: a stock streamer cannot enable the arm). This is the
// console variant; enabling over ROS 1 has its own.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "emulator_process.hpp"
#include "run_vfix.hpp"

namespace {

TEST(DvrkMtmLoop, AnArmInFaultIsRecoveredWithoutARestart) {
  const int port = vfix::test::free_udp_port();
  ASSERT_GT(port, 0);
  vfix::test::EmulatorProcess mtm(
      "mtm --homed --fault-at 1.0 --fault-for 0.5 --console-home-at 2.0 --peer 127.0.0.1:" + std::to_string(port));
  ASSERT_TRUE(mtm.started()) << mtm.output();
  const vfix::test::Result r =
      vfix::test::run("run --master dvrk_mtm --set dvrk_mtm.port=" + std::to_string(port) +
                      " --slave none --fixture wall --seconds 4 --no-rt --json");
  ASSERT_EQ(r.code, 0) << r.out << "\n" << mtm.output();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("\"device_faults\": \\{\\s*\"master\": ([0-9]+)")))
      << r.out;
  EXPECT_EQ(m[1], "1") << r.out;
  EXPECT_GT(vfix::test::json_number(r.out, "fault_ticks"), 100) << r.out;
  EXPECT_EQ(vfix::test::json_number(r.out, "fault_force_max_N"), 0) << r.out;
  EXPECT_EQ(vfix::test::json_number(r.out, "recoveries"), 1) << r.out << "\n" << mtm.output();
  // Reported on stderr as it happens (r.out holds both streams).
  EXPECT_NE(r.out.find("master dvrk_mtm: faulted (operating_state FAULT)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("master dvrk_mtm: recovered at"), std::string::npos) << r.out;
  // Nothing but the operator's Home at the console (2 s) enables the arm
  // again (the fault clears to DISABLED at 1.5 s, and vfix sends no
  // state_command): the recovery that succeeded came after it (an attempt
  // begun before it waits, and logs that it waits; one begun after it
  // finds the arm ready, so neither line is certain).
  mtm.stop();
  EXPECT_NE(mtm.output().find("the operator pressed Power On, then Home"), std::string::npos) << mtm.output();
  EXPECT_EQ(mtm.output().find("state_command over the streamer"), std::string::npos)
      << "vfix sent state_command over the streamer\n" << mtm.output();
}

}  // namespace
