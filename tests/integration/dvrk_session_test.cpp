// scripts/dvrk_session.vfx, unchanged, two ways: against the two device
// emulators (`vfix emulate mtm --ros`, `vfix emulate slave`, each a process
// speaking its protocol on loopback, the script's own ports, and a
// rosmaster of the test's own) and on the script's `simulate` stand-ins
// (--simulate, no network). The emulated arm starts disabled and unhomed,
// as a stock console's does: vfix enables and homes it over ROS 1. The
// model-mediated session must behave the same within tolerance: the
// master's and the slave's forces and where both end up, with no silence
// and no refusal on the links beyond the streamer's re-sent samples.
// (Measured when written: the means agree to 0.1 %, the final positions to
// 10 um.) And a coag pedal pressed the way the dVRK console publishes it
// (sensor_msgs/Joy on /footpedals/coag) fires the script's pedal rule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>
#include <string>

#include "emulator_process.hpp"
#include "run_vfix.hpp"
#include "support/ros_master.hpp"

namespace {

using vfix::test::EmulatorProcess;
using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

const std::string kScript = std::string(VFIX_SCRIPTS) + "/dvrk_session.vfx";
const std::string kMtm = "mtm --ros --grasp-on-command --trajectory circle --centre 30,30,12 --radius 10 --lap 6";

[[maybe_unused]] auto* const g_master_env =
    ::testing::AddGlobalTestEnvironment(new vfix::mtmtest::RosMasterEnvironment);

struct Session {
  double f_master_mean = 0, f_master_max = 0, f_slave_max = 0;
  double master_p[3] = {0, 0, 0}, slave_p[3] = {0, 0, 0};
  double watchdog_trips = -1;
};

bool vec(const std::string& json, const std::string& key, double out[3]) {
  const std::string num = "\\s*(-?[0-9.eE+-]+)\\s*";
  const std::regex re("\"" + key + "\": \\[" + num + "," + num + "," + num + "\\]");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return false;
  for (int i = 0; i < 3; ++i) out[i] = std::stod(m[i + 1]);
  return true;
}

Session parse(const std::string& json) {
  Session s;
  s.f_master_mean = json_number(json, "master_force_mean_N");
  s.f_master_max = json_number(json, "master_force_max_N");
  s.f_slave_max = json_number(json, "slave_force_max_N");
  s.watchdog_trips = json_number(json, "watchdog_trips");
  EXPECT_TRUE(vec(json, "master_p_final_m", s.master_p)) << json;
  EXPECT_TRUE(vec(json, "slave_p_final_m", s.slave_p)) << json;
  return s;
}

// The emulator's count of re-sent measured_cp (its summary line).
double resent(const std::string& emulator_output) {
  std::smatch m;
  if (!std::regex_search(emulator_output, m, std::regex("resent ([0-9]+)"))) return 0;
  return std::stod(m[1]);
}

double distance(const double a[3], const double b[3]) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(DvrkSession, TheSameScriptOnTheEmulatorsAndOnTheSimulatedDevices) {
  VFIX_NEED_ROS_MASTER();
  // The stand-ins' parameters, as the script's header tells a user to run
  // the emulators.
  // Three processes in real time, with the devices' 30 ms watchdogs
  // between them: on a loaded machine a descheduled emulator or haptic
  // thread is a silence, and the sessions then differ by it. So the
  // emulators and vfix's haptic thread run SCHED_FIFO where this process
  // may grant it (CI runs as root); where it may not, a loaded machine can
  // still fail this test (label timing, alone: SERIAL).
  using Priority = EmulatorProcess::Priority;
  EmulatorProcess mtm(kMtm, Priority::realtime);
  ASSERT_TRUE(mtm.started()) << mtm.output();
  EmulatorProcess slave("slave --port 25000 --environment " + std::string(VFIX_ASSETS) +
                            "/phantom-deformed.ply --initial-position 40,30,20",
                        Priority::realtime);
  ASSERT_TRUE(slave.started()) << slave.output();
  ASSERT_EQ(slave.port(), 25000) << "is another slave emulator running? " << slave.output();
  if (!mtm.realtime() || !slave.realtime())
    std::printf("[ info ] SCHED_FIFO refused: the emulators run at normal priority\n");

  const Result emulated = run("run " + kScript + " --json");
  ASSERT_EQ(emulated.code, 0) << emulated.out << "\nmtm:\n" << mtm.output() << "\nslave:\n" << slave.output();
  mtm.stop();
  slave.stop();
  const std::string emulated_emu = mtm.output();
  const Result simulated = run("run " + kScript + " --simulate --json");
  ASSERT_EQ(simulated.code, 0) << simulated.out;
  EXPECT_NE(simulated.out.find("--simulate: master: dvrk_mtm -> sim_master"), std::string::npos)
      << simulated.out;

  const Session e = parse(emulated.out), s = parse(simulated.out);
  EXPECT_EQ(e.watchdog_trips, 0) << emulated.out;
  EXPECT_EQ(s.watchdog_trips, 0) << simulated.out;
  // The session did something: the hand rode the model at about 0.7 N and
  // the slave pressed the tissue.
  EXPECT_GT(s.f_master_mean, 0.3) << simulated.out;
  EXPECT_GT(s.f_slave_max, 0.5) << simulated.out;
  // Within tolerance: the network adds a tick of delay each way and the
  // dVRK renders the fixture's element at 1.5 kHz itself; a loaded machine
  // adds jitter to the emulators' real time.
  EXPECT_NEAR(e.f_master_mean, s.f_master_mean, 0.1 * s.f_master_mean) << emulated.out;
  EXPECT_NEAR(e.f_master_max, s.f_master_max, 0.2 * s.f_master_max) << emulated.out;
  EXPECT_NEAR(e.f_slave_max, s.f_slave_max, 0.2 * s.f_slave_max) << emulated.out;
  EXPECT_LT(distance(e.master_p, s.master_p), 2e-3) << emulated.out;
  EXPECT_LT(distance(e.slave_p, s.slave_p), 2e-3) << emulated.out;

  // Enabled and homed over ROS, every command valid in the arm's state.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(emulated_emu, m, std::regex("state_command ([0-9]+) taken, ([0-9]+) refused")))
      << emulated_emu;
  EXPECT_GE(std::stoi(m[1]), 2) << emulated_emu;
  EXPECT_EQ(m[2], "0") << emulated_emu;
  // The links: both devices heard, no refusal but the streamer's re-sent
  // samples (a repeated Timestamp: at most one per re-send), the fixture
  // rendered on the dVRK as servo_ci (the fallback only during the start
  // ramp).
  // Each link's object: its plugin, then (after its counts) its refusals.
  const std::regex link("\"plugin\": \"([a-z_]+)\"[^}]*\"rejected\": \\{([^}]*)\\}");
  int links = 0;
  for (auto it = std::sregex_iterator(emulated.out.begin(), emulated.out.end(), link);
       it != std::sregex_iterator(); ++it, ++links) {
    const std::string plugin = (*it)[1], counts = (*it)[2];
    std::smatch n;
    for (std::string rest = counts; std::regex_search(rest, n, std::regex("\"([a-z_]+)\": ([0-9]+)"));
         rest = n.suffix()) {
      if (plugin == "dvrk_mtm" && n[1] == "sequence")
        EXPECT_LE(std::stod(n[2]), resent(emulated_emu)) << emulated.out << emulated_emu;
      else
        EXPECT_EQ(n[2], "0") << plugin << ": " << n[1] << " refusals\n" << emulated.out;
    }
  }
  EXPECT_EQ(links, 2) << emulated.out;
  EXPECT_NE(emulated.out.find("\"plugin\": \"dvrk_mtm\""), std::string::npos) << emulated.out;
  EXPECT_NE(emulated.out.find("\"plugin\": \"cartesian_slave\""), std::string::npos) << emulated.out;
  const double fallbacks = json_number(emulated.out, "fallbacks");
  ASSERT_NE(fallbacks, -1) << "no link fallbacks in the report (json_number's -1)\n" << emulated.out;
  EXPECT_LT(fallbacks, 2000) << "most of the session should be exact servo_ci\n" << emulated.out;
}

TEST(DvrkSession, ACoagPressPublishedAsTheConsoleDoesFiresThePedalRule) {
  VFIX_NEED_ROS_MASTER();
  using Priority = EmulatorProcess::Priority;
  // At 3 s, well after activation (the arm is enabled and homed first).
  EmulatorProcess mtm(kMtm + " --press coag@3", Priority::realtime);
  ASSERT_TRUE(mtm.started()) << mtm.output();
  EmulatorProcess slave("slave --port 25000 --environment " + std::string(VFIX_ASSETS) +
                            "/phantom-deformed.ply --initial-position 40,30,20",
                        Priority::realtime);
  ASSERT_TRUE(slave.started()) << slave.output();
  const Result r = run("run " + kScript + " --json");
  mtm.stop();
  slave.stop();
  ASSERT_EQ(r.code, 0) << r.out << "\nmtm:\n" << mtm.output();
  // The rule's report: fired once, and the mode switched to free.
  const std::regex rule(R"re(pedal\(\\"coag\\"\) in follow -> free"[^}]*"fired": ([0-9]+))re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, rule)) << r.out;
  EXPECT_EQ(m[1], "1") << r.out;
}

}  // namespace
