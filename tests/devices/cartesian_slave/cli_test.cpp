// `vfix emulate slave` as a process, and the plugin driving it: the
// command a lab runs before a script, end to end on loopback.
#include "slave_rig.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <sys/wait.h>
#include <thread>

namespace vfix::slavetest {
namespace {

std::string run_capture(const std::string& cmd, int* status) {
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[256];
  while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  *status = p != nullptr ? pclose(p) : -1;
  return out;
}

TEST(EmulateSlaveCli, RunsTheStageBehindThePort) {
  const std::string cmd = std::string(VFIX_BINARY) +
                          " emulate slave --port 0 --duration 2 --initial-position 1,2,30 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[256] = {0};
  ASSERT_NE(std::fgets(line, sizeof line, p), nullptr);
  const std::string first = line;
  const std::size_t at = first.find("listening on 127.0.0.1:");
  ASSERT_NE(at, std::string::npos) << first;
  const int port = std::stoi(first.substr(at + 23));

  simtest::Library lib(cartesian_slave_path());
  {
    simtest::Device dev(lib, slave_values(lib, static_cast<uint16_t>(port), 1.5));
    dev.start();
    vfix_device_state s = simtest::blank_state();
    const auto t0 = std::chrono::steady_clock::now();
    const Vec3 target(0.001, 0.002, 0.031);
    bool started_there = false, reached = false;
    for (int k = 0; k < 1200 && !reached; ++k) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ASSERT_EQ(dev.read(t, s), VFIX_RW_OK);
      if (s.valid != 0 && !started_there)
        started_there = (as_vec3(s.p_WT) - Vec3(0.001, 0.002, 0.030)).norm() < 1e-4;
      reached = s.valid != 0 && (as_vec3(s.p_WT) - target).norm() < 1e-4;
      dev.write(t, simtest::servo_cp(target));
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    EXPECT_TRUE(started_there);  // --initial-position, in mm
    EXPECT_TRUE(reached) << as_vec3(s.p_WT).transpose();
  }
  std::string rest;
  while (std::fgets(line, sizeof line, p) != nullptr) rest += line;
  const int status = pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << rest;
  EXPECT_NE(rest.find("commands applied"), std::string::npos) << rest;
}

// The engine's own loop against the emulator process, which falls silent:
// the run reports the slave's watchdog trip.
TEST(EmulateSlaveCli, TheLoopReportsASilentSlave) {
  const std::string emu_cmd = std::string(VFIX_BINARY) +
                              " emulate slave --port 0 --duration 4 --silent-after 1.2 2>&1";
  std::FILE* emu = popen(emu_cmd.c_str(), "r");
  ASSERT_NE(emu, nullptr);
  char line[256] = {0};
  ASSERT_NE(std::fgets(line, sizeof line, emu), nullptr);
  const std::string first = line;
  const std::size_t at = first.find("listening on 127.0.0.1:");
  ASSERT_NE(at, std::string::npos) << first;
  const std::string port = std::to_string(std::stoi(first.substr(at + 23)));
  int status = 0;
  const std::string out =
      run_capture(std::string(VFIX_BINARY) + " run --slave cartesian_slave --set cartesian_slave.port=" +
                      port + " --seconds 1.5 --no-rt 2>&1",
                  &status);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_NE(out.find("cartesian_slave: no valid state within the watchdog"), std::string::npos)
      << out;
  const std::size_t w = out.find("watchdog ");
  ASSERT_NE(w, std::string::npos) << out;
  const std::string report = out.substr(w, out.find('\n', w) - w);
  EXPECT_EQ(report.find(" 0 trips"), std::string::npos) << report;
  EXPECT_NE(report.find(" trips"), std::string::npos) << report;
  std::string rest;
  while (std::fgets(line, sizeof line, emu) != nullptr) rest += line;
  pclose(emu);
}

TEST(EmulateSlaveCli, LoadsThePhantom) {
  int status = 0;
  const std::string out = run_capture(std::string(VFIX_BINARY) +
                                          " emulate slave --port 0 --duration 0.1 --environment " +
                                          VFIX_ASSETS_DIR + "/phantom-deformed.ply 2>&1",
                                      &status);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_NE(out.find("listening on"), std::string::npos) << out;
}

TEST(EmulateSlaveCli, RefusesBadOptionsByName) {
  int status = 0;
  std::string out = run_capture(std::string(VFIX_BINARY) + " emulate slave --loss 1.5 2>&1", &status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(out.find("--loss"), std::string::npos) << out;
  out = run_capture(std::string(VFIX_BINARY) + " emulate slave --peer nowhere 2>&1", &status);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(out.find("--peer"), std::string::npos) << out;
  out = run_capture(std::string(VFIX_BINARY) + " emulate slave --bind 10.1.2.3 --port 0 --duration 0 2>&1",
                    &status);
  // Naming a network address is allowed; binding it fails on a machine
  // without it, with the address in the message.
  if (WEXITSTATUS(status) != 0) {
    EXPECT_NE(out.find("10.1.2.3"), std::string::npos) << out;
  }
  out = run_capture(std::string(VFIX_BINARY) + " emulate slave --environment /nonexistent.stl 2>&1",
                    &status);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(out.find("nonexistent"), std::string::npos) << out;
}

}  // namespace
}  // namespace vfix::slavetest
