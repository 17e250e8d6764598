// The attacks of issue 17 end to end: `vfix run` (its own loop, in real
// time where this process may grant it) against `vfix emulate mtm|slave`
// processes that attack the link, each as the issue probed it:
//  - a second sender of forged states at 1 kHz from another port: nothing
//    of it reaches the engine, the force stays what it was, no watchdog
//    trips, the report counts it as foreign;
//  - a stale emulator on another port: refused at configure without
//    host_port, ignored (and counted) with it;
//  - far-future Timestamps (sequences, for the slave) in the stream: each
//    refused, no genuine sample refused, no watchdog trip;
//  - a flood of 50 000 datagrams/s from another port: the kernel's drops
//    are counted and reported beside vfix's own rejects (the flood is a
//    denial of service the watchdogs answer with zero force: no trip count
//    is asserted there).
// Three processes against 30 ms watchdogs: alone (SERIAL), label timing.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "emulator_process.hpp"
#include "run_vfix.hpp"

namespace {

using vfix::test::EmulatorProcess;
using vfix::test::json_number;
using vfix::test::Result;
using Priority = EmulatorProcess::Priority;

std::string port_text(int port) { return std::to_string(port); }

// The mtm session every case runs: the wall at z = 0, the arm held on it.
Result run_master(int port, const std::string& extra = "") {
  return vfix::test::run("run --master dvrk_mtm --set dvrk_mtm.port=" + port_text(port) + extra +
                         " --slave none --fixture wall --seconds 3 --json");
}

// The first number after "key" in the emulator's summary line.
double emulator_count(const std::string& out, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(key + " ([0-9]+)"))) return -1;
  return std::stod(m[1]);
}

TEST(LoopAttacks, AHijackOfTheMasterMovesNothingAndTripsNoWatchdog) {
  const int port = vfix::test::free_udp_port();
  EmulatorProcess mtm("mtm --homed --hijack-after 1.0 --peer 127.0.0.1:" + port_text(port), Priority::realtime);
  ASSERT_TRUE(mtm.started()) << mtm.output();
  const Result r = run_master(port);
  mtm.stop();
  const std::string emu = mtm.output();
  ASSERT_EQ(r.code, 0) << r.out << "\n" << emu;
  EXPECT_EQ(json_number(r.out, "watchdog_trips"), 0) << r.out;
  EXPECT_EQ(json_number(r.out, "silent_trips"), 0) << r.out;
  // The forged pose is 30 mm inside the wall: had the engine taken it, the
  // wall would have pushed with newtons. It stayed what it was.
  EXPECT_LT(json_number(r.out, "master_force_max_N"), 0.5) << r.out;
  EXPECT_GT(json_number(r.out, "foreign_sender"), 1000) << r.out;
  // Nothing taken from the forger: the only stale ones are the stock
  // streamer's re-sends of an unchanged measured_cp (the emulator's
  // "resent", over its whole run).
  ASSERT_GE(emulator_count(emu, "resent"), 0) << emu;
  EXPECT_LE(json_number(r.out, "sequence"), emulator_count(emu, "resent")) << r.out << "\n" << emu;
  EXPECT_NE(r.out.find("dvrk_mtm: a second streamer at 127.0.0.1:"), std::string::npos) << r.out;
  EXPECT_NE(emu.find(" 0 datagrams got back"), std::string::npos) << "vfix answered the forger\n" << emu;
  std::printf("[ info ] hijack: %.0f forged refused as foreign, master force max %.3f N\n",
              json_number(r.out, "foreign_sender"), json_number(r.out, "master_force_max_N"));
}

TEST(LoopAttacks, AStaleEmulatorIsRefusedWithoutHostPortAndIgnoredWithIt) {
  const int port = vfix::test::free_udp_port();
  const int intended_port = vfix::test::free_udp_port();
  EmulatorProcess stale("mtm --homed --peer 127.0.0.1:" + port_text(port), Priority::realtime);
  ASSERT_TRUE(stale.started()) << stale.output();
  EmulatorProcess intended("mtm --homed --port " + port_text(intended_port) + " --peer 127.0.0.1:" +
                               port_text(port),
                           Priority::realtime);
  ASSERT_TRUE(intended.started()) << intended.output();
  // Without host_port, the first speaker would be pinned: vfix refuses to guess.
  const Result guess = run_master(port);
  EXPECT_NE(guess.code, 0) << guess.out;
  EXPECT_NE(guess.out.find("two streamers send measured_cp"), std::string::npos) << guess.out;
  EXPECT_NE(guess.out.find("127.0.0.1:" + port_text(stale.port())), std::string::npos) << guess.out;
  EXPECT_NE(guess.out.find("127.0.0.1:" + port_text(intended_port)), std::string::npos) << guess.out;
  // With it, the intended one is commanded, the stale one never hears from vfix.
  const Result r = run_master(port, " --set dvrk_mtm.host_port=" + port_text(intended_port));
  stale.stop();
  intended.stop();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "watchdog_trips"), 0) << r.out;
  EXPECT_GT(json_number(r.out, "foreign_sender"), 1000) << r.out;
  EXPECT_NE(r.out.find("pinned to the streamer at 127.0.0.1:" + port_text(intended_port) + " (host_port)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(emulator_count(stale.output(), "received"), 0) << stale.output();
  EXPECT_GT(emulator_count(intended.output(), "servo_ci"), 10) << intended.output();
  std::printf("[ info ] stale emulator: %.0f of its datagrams refused as foreign\n",
              json_number(r.out, "foreign_sender"));
}

TEST(LoopAttacks, FarFutureTimestampsAreRefusedAndTripNoWatchdog) {
  const int port = vfix::test::free_udp_port();
  EmulatorProcess mtm("mtm --homed --far-future-at 1.0 --far-future-count 20 --peer 127.0.0.1:" +
                          port_text(port),
                      Priority::realtime);
  ASSERT_TRUE(mtm.started()) << mtm.output();
  const Result r = run_master(port);
  mtm.stop();
  ASSERT_EQ(r.code, 0) << r.out << "\n" << mtm.output();
  EXPECT_NE(mtm.output().find("far-future 20 sent"), std::string::npos) << mtm.output();
  EXPECT_EQ(json_number(r.out, "value"), 20) << r.out;
  ASSERT_GE(emulator_count(mtm.output(), "resent"), 0) << mtm.output();
  EXPECT_LE(json_number(r.out, "sequence"), emulator_count(mtm.output(), "resent"))
      << "a genuine sample refused\n" << r.out << "\n" << mtm.output();
  EXPECT_EQ(json_number(r.out, "watchdog_trips"), 0) << r.out;
  EXPECT_EQ(json_number(r.out, "silent_trips"), 0) << r.out;
  std::printf("[ info ] far-future: %.0f refused (bad value), %.0f stale, %.0f watchdog trips\n",
              json_number(r.out, "value"), json_number(r.out, "sequence"), json_number(r.out, "watchdog_trips"));
}

TEST(LoopAttacks, AFloodOfTheMasterIsCountedInTheKernelsDrops) {
  const int port = vfix::test::free_udp_port();
  EmulatorProcess mtm("mtm --homed --flood 50000 --flood-after 1.0 --peer 127.0.0.1:" + port_text(port),
                      Priority::realtime);
  ASSERT_TRUE(mtm.started()) << mtm.output();
  const Result r = run_master(port);
  mtm.stop();
  ASSERT_EQ(r.code, 0) << r.out << "\n" << mtm.output();
  // 50 000/s against 32 a tick read: the socket overflows, and says so.
  EXPECT_GT(json_number(r.out, "kernel_dropped"), 1000) << r.out;
  EXPECT_GT(json_number(r.out, "foreign_sender"), 1000) << r.out;
  EXPECT_LT(json_number(r.out, "master_force_max_N"), 0.5) << r.out;
  std::printf("[ info ] flood: %.0f refused as foreign, %.0f dropped by the kernel, %.0f watchdog trips\n",
              json_number(r.out, "foreign_sender"), json_number(r.out, "kernel_dropped"),
              json_number(r.out, "watchdog_trips"));
}

// The slave: the session holds the probe in free space (a script-free run).
Result run_slave(int port, const std::string& extra = "") {
  return vfix::test::run("run --slave cartesian_slave --set cartesian_slave.port=" + port_text(port) + extra +
                         " --seconds 3 --json");
}

TEST(LoopAttacks, AHijackOfTheSlaveMovesNothingAndTripsNoWatchdog) {
  EmulatorProcess slave("slave --port 0 --hijack-after 1.0", Priority::realtime);
  ASSERT_TRUE(slave.started()) << slave.output();
  const Result r = run_slave(slave.port());
  slave.stop();
  const std::string emu = slave.output();
  ASSERT_EQ(r.code, 0) << r.out << "\n" << emu;
  EXPECT_EQ(json_number(r.out, "watchdog_trips"), 0) << r.out;
  // The forger claims 3 N on the tool: the engine never saw it.
  EXPECT_LT(json_number(r.out, "slave_force_max_N"), 0.5) << r.out;
  EXPECT_GT(json_number(r.out, "foreign_sender"), 1000) << r.out;
  EXPECT_NE(r.out.find("cartesian_slave: datagrams from 127.0.0.1:"), std::string::npos) << r.out;
  EXPECT_NE(emu.find(" 0 datagrams got back"), std::string::npos) << emu;
  std::printf("[ info ] slave hijack: %.0f forged refused as foreign, slave force max %.3f N\n",
              json_number(r.out, "foreign_sender"), json_number(r.out, "slave_force_max_N"));
}

TEST(LoopAttacks, AStaleSlaveIsRefusedWithALearntPortAndIgnoredWithTheFixedOne) {
  const int local = vfix::test::free_udp_port();
  EmulatorProcess stale("slave --port 0 --initial-position 100,100,100 --send-to 127.0.0.1:" + port_text(local),
                        Priority::realtime);
  ASSERT_TRUE(stale.started()) << stale.output();
  EmulatorProcess slave("slave --port 0", Priority::realtime);
  ASSERT_TRUE(slave.started()) << slave.output();
  const std::string at = " --set cartesian_slave.local_port=" + port_text(local);
  const Result guess = run_slave(slave.port(), at + " --set cartesian_slave.slave_send_port=0");
  EXPECT_NE(guess.code, 0) << guess.out;
  EXPECT_NE(guess.out.find("two senders of state"), std::string::npos) << guess.out;
  const Result r = run_slave(slave.port(), at);
  stale.stop();
  slave.stop();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "watchdog_trips"), 0) << r.out;
  EXPECT_GT(json_number(r.out, "foreign_sender"), 1000) << r.out;
  EXPECT_NE(stale.output().find(" 0 commands applied"), std::string::npos) << stale.output();
  std::printf("[ info ] stale slave: %.0f of its states refused as foreign\n",
              json_number(r.out, "foreign_sender"));
}

TEST(LoopAttacks, FarAheadSequencesAreRefusedAndTripNoWatchdog) {
  EmulatorProcess slave("slave --port 0 --far-future-at 1.0 --far-future-count 20", Priority::realtime);
  ASSERT_TRUE(slave.started()) << slave.output();
  const Result r = run_slave(slave.port());
  slave.stop();
  ASSERT_EQ(r.code, 0) << r.out << "\n" << slave.output();
  EXPECT_NE(slave.output().find("far-future 20 sent"), std::string::npos) << slave.output();
  EXPECT_EQ(json_number(r.out, "value"), 20) << r.out;
  EXPECT_EQ(json_number(r.out, "sequence"), 0) << r.out;
  EXPECT_EQ(json_number(r.out, "watchdog_trips"), 0) << r.out;
  std::printf("[ info ] slave far-ahead: %.0f refused (bad value), %.0f stale, %.0f watchdog trips\n",
              json_number(r.out, "value"), json_number(r.out, "sequence"), json_number(r.out, "watchdog_trips"));
}

TEST(LoopAttacks, AFloodOfTheSlaveIsCountedInTheKernelsDrops) {
  EmulatorProcess slave("slave --port 0 --flood 50000 --flood-after 1.0", Priority::realtime);
  ASSERT_TRUE(slave.started()) << slave.output();
  // 16 a tick read (the default 64 would keep up with 50 000/s).
  const Result r = run_slave(slave.port(), " --set cartesian_slave.max_datagrams_per_read=16");
  slave.stop();
  ASSERT_EQ(r.code, 0) << r.out << "\n" << slave.output();
  EXPECT_GT(json_number(r.out, "kernel_dropped"), 1000) << r.out;
  EXPECT_GT(json_number(r.out, "foreign_sender"), 1000) << r.out;
  std::printf("[ info ] slave flood: %.0f refused as foreign, %.0f dropped by the kernel\n",
              json_number(r.out, "foreign_sender"), json_number(r.out, "kernel_dropped"));
}

}  // namespace
