// The engine's own loop against `vfix emulate mtm` (a process) that falls
// silent: the run's report shows the engine's watchdog trip and its silent
// ticks, and the plugin's own watchdog trip in the links section.
#include <gtest/gtest.h>

#include <string>

#include "emulator_process.hpp"
#include "run_vfix.hpp"

namespace {

TEST(DvrkMtmLoop, ASilentStreamerIsReportedByTheLoop) {
  const int port = vfix::test::free_udp_port();
  ASSERT_GT(port, 0);
  vfix::test::EmulatorProcess mtm("mtm --homed --silent-after 1.0 --peer 127.0.0.1:" +
                                  std::to_string(port));
  ASSERT_TRUE(mtm.started()) << mtm.output();
  const vfix::test::Result r =
      vfix::test::run("run --master dvrk_mtm --set dvrk_mtm.port=" + std::to_string(port) +
                      " --slave none --fixture wall --seconds 2 --no-rt --json");
  ASSERT_EQ(r.code, 0) << r.out << "\n" << mtm.output();
  // Silent from about 1 s of the emulator's clock to the end: one trip,
  // and most of the second second spent silent (zero force sent).
  EXPECT_EQ(vfix::test::json_number(r.out, "watchdog_trips"), 1) << r.out;
  EXPECT_GT(vfix::test::json_number(r.out, "watchdog_silent_ticks"), 500) << r.out;
  EXPECT_GE(vfix::test::json_number(r.out, "silent_trips"), 1) << r.out;
}

}  // namespace
