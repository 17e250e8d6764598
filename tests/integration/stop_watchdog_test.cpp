// A normal stop trips no watchdog (issue 17): over 50 `vfix run` sessions
// that end by their duration, commanding an emulated MTM and an emulated
// Cartesian slave (both in this process), the loop's last tick sends every
// device its zero or hold before the main thread tears the session down,
// so neither the slave's 30 ms command watchdog nor a plugin's own
// no-write watchdog ever has to act, and the guardian sends nothing.
#include "emulate/mtm_emulator.hpp"
#include "emulate/slave_emulator.hpp"
#include "integration/emulator_process.hpp"
#include "integration/run_vfix.hpp"
#include "unit/concurrency/sanitizer_build.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {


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
  // Fewer under a sanitizer (each session starts a sanitized vfix: ~0.6 s
  // of the CI's ASan run per stop); the release suite keeps the fifty.
  const int stops = vfix::test::kSanitized ? 20 : 50;
  for (int stop = 0; stop < stops; ++stop) {
    const vfix::test::Result r = vfix::test::run(args);
    ASSERT_EQ(r.code, 0) << "stop " << stop << "\n" << r.out;
    EXPECT_FALSE(std::regex_search(r.out, tripped)) << "stop " << stop << "\n" << r.out;
    EXPECT_EQ(r.out.find("vfix-guardian: session"), std::string::npos) << r.out;
    EXPECT_EQ(slave.counters().watchdog_trips, 0u)
        << "stop " << stop << ": the slave's command watchdog had to hold it\n" << r.out;
    // The arm was left at zero (the dVRK would keep anything else).
    EXPECT_NE(mtm.zero_since_ns(), 0) << "stop " << stop << "\n" << r.out;
    if (HasFailure()) break;
  }
  EXPECT_GT(mtm.counters().servo_ci, 0u);
  EXPECT_GT(slave.counters().commands_applied, 0u);
  slave.stop();
  mtm.stop();
  std::filesystem::remove(script);
}

}  // namespace
