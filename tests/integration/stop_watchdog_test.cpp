// A normal stop trips no watchdog (issue 17): over 50 `vfix run` sessions
// that end by their duration, commanding an emulated MTM and an emulated
// Cartesian slave (both in this process), the loop's last tick sends every
// device its zero or hold before the main thread tears the session down,
// so neither the slave's 30 ms command watchdog nor a plugin's own
// no-write watchdog ever has to act, and the guardian sends nothing.
//
// Every stop is judged, except one during which the machine itself froze
// (support/platform_stalls.hpp: a SCHED_FIFO thread per CPU above the
// engine's): a stop that fails only in ways such a freeze explains is run
// again instead, at most kMaxRedone times, and said so. "Explains" is
// strict: a guardian zero needs the freeze to cover all but less than half
// of the guard timeout of the silence it reports (its heartbeat_ns..sent_ns);
// a watchdog trip of the slave or of the MTM's link, a freeze of at least
// half the 30 ms watchdog during that run. So fifty (twenty under a
// sanitizer) judged stops, as before, none of them with a trip.
#include "emulate/mtm_emulator.hpp"
#include "emulate/slave_emulator.hpp"
#include "integration/emulator_process.hpp"
#include "integration/run_vfix.hpp"
#include "support/platform_stalls.hpp"
#include "unit/concurrency/sanitizer_build.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <cstdio>
#include <regex>
#include <string>
#include <vector>

namespace {

using vfix::test::PlatformStalls;

// The guard timeout of both devices: 0.8 x their 30 ms watchdog.
constexpr int64_t kGuardTimeoutNs = 24'000'000;
constexpr int64_t kHalfWatchdogNs = 15'000'000;
constexpr int kMaxRedone = 3;

// What went wrong in one stop, and whether a freeze of the machine
// explains all of it.
struct StopVerdict {
  std::vector<std::string> failures;
  bool explained = true;
  void fail(std::string what, bool by_freeze) {
    failures.push_back(std::move(what));
    explained = explained && by_freeze;
  }
};

TEST(NormalStop, TripsNoWatchdogOverFiftyStops) {
  const int mtm_port = vfix::test::free_udp_port();
  vfix::emulate::MtmEmulatorOptions mo;
  mo.destination = vfix::devio::Endpoint{0x7f000001u, static_cast<uint16_t>(mtm_port)};
  mo.start_homed = true;
  vfix::emulate::MtmEmulator mtm(mo);
  std::string error;
  ASSERT_TRUE(mtm.open(error)) << error;
  vfix::emulate::SlaveEmulatorConfig so;
  vfix::emulate::SlaveEmulator slave(so);
  ASSERT_TRUE(slave.open(error)) << error;
  mtm.start();
  slave.start();
  // Ended by a rule, as a session is: the behaviour-selection thread is
  // then one more thing the main thread stops before it deactivates.
  const std::filesystem::path script =
      std::filesystem::temp_directory_path() /
      ("vfix-stop-" + std::to_string(::getpid()) + ".vfx");
  {
    std::ofstream out(script);
    out << "device master = dvrk_mtm(port: " << mtm_port << ")\n"
        << "device slave = cartesian_slave(port: " << slave.local().port << ")\n"
        << "fixture w = wall(point: (0, 0, 5) mm)\n"
        << "mode follow = position_following(fixtures: w)\n"
        << "on timer(0.2 s) -> stop\n";
  }
  const std::string args = "run " + script.string() + " --json";
  const std::regex tripped("\"silent_trips\": [1-9]");
  const std::regex guardian_zero("heartbeat_ns ([0-9]+), sent_ns ([0-9]+)");
  // Fewer under a sanitizer (each session starts a sanitized vfix: ~0.6 s
  // of the CI's ASan run per stop); the release suite keeps the fifty.
  const int stops = vfix::test::kSanitized ? 20 : 50;
  PlatformStalls machine;
  if (!machine.realtime())
    std::printf("[ info ] no SCHED_FIFO for the freeze monitor: a freeze is also the scheduler's choice\n");
  int judged = 0, redone = 0;
  for (int attempt = 0; judged < stops; ++attempt) {
    const uint64_t slave_trips = slave.counters().watchdog_trips;
    const int64_t t0 = PlatformStalls::now_ns();
    const vfix::test::Result r = vfix::test::run(args);
    const int64_t t1 = PlatformStalls::now_ns();
    ASSERT_EQ(r.code, 0) << "stop " << attempt << "\n" << r.out;
    const bool long_freeze = machine.longest_ns(t0, t1) >= kHalfWatchdogNs;
    StopVerdict v;
    if (std::regex_search(r.out, tripped)) v.fail("the MTM link's silence watchdog tripped", long_freeze);
    if (slave.counters().watchdog_trips != slave_trips)
      v.fail("the slave's command watchdog had to hold it", long_freeze);
    // The arm was left at zero (the dVRK would keep anything else).
    if (mtm.zero_since_ns() == 0) v.fail("the MTM was not left at zero", false);
    // Each zero the guardian sent, with the silence it saw; a guardian
    // line without those times explains nothing.
    std::size_t at = 0;
    while ((at = r.out.find("vfix-guardian: session", at)) != std::string::npos) {
      const std::size_t end = r.out.find('\n', at);
      const std::string line = r.out.substr(at, end == std::string::npos ? std::string::npos : end - at);
      at = end == std::string::npos ? r.out.size() : end;
      std::smatch m;
      if (!std::regex_search(line, m, guardian_zero)) {
        v.fail("the guardian acted: " + line, false);
        continue;
      }
      const int64_t beat = std::stoll(m[1]), sent = std::stoll(m[2]);
      const int64_t unexplained = (sent - beat) - machine.frozen_ns(beat, sent);
      v.fail("the guardian zeroed a device after " + std::to_string((sent - beat) / 1000) +
                 " us of silence, " + std::to_string(unexplained / 1000) +
                 " us of it not a freeze of the machine",
             unexplained < kGuardTimeoutNs / 2);
    }
    if (v.failures.empty()) {
      ++judged;
      continue;
    }
    std::string what;
    for (const std::string& f : v.failures) what += "  " + f + "\n";
    const std::string freezes = PlatformStalls::describe(machine.within(t0, t1));
    if (v.explained && redone < kMaxRedone) {
      ++redone;
      std::printf("[ info ] stop %d: the machine froze (%s), which explains\n%s  : not judged, run again\n",
                  attempt, freezes.c_str(), what.c_str());
      continue;
    }
    ADD_FAILURE() << "stop " << attempt << " (" << judged << " judged, " << redone
                  << " run again after a freeze of the machine):\n"
                  << what << "freezes of the machine during it: " << freezes << "\n"
                  << r.out;
    break;
  }
  EXPECT_GT(mtm.counters().servo_ci, 0u);
  EXPECT_GT(slave.counters().commands_applied, 0u);
  slave.stop();
  mtm.stop();
  std::filesystem::remove(script);
}

}  // namespace
