// `vfix run` for 10 s at 1 kHz, the foundation's acceptance run. Alone
// (RUN_SERIAL) so that other tests do not take its CPU.
#include <gtest/gtest.h>

#include <string>

#include "run_vfix.hpp"

namespace {

using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

TEST(VfixCli, TenSecondsAtOneKilohertzReportsTicksPercentilesAndMisses) {
  const Result r = run("run --master sim_master --slave sim_slave --fixture wall --seconds 10 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GE(json_number(r.out, "ticks"), 9990) << r.out;
  for (const char* key : {"p50", "p99", "p999", "max", "deadline_misses", "jitter"})
    EXPECT_NE(r.out.find(std::string("\"") + key), std::string::npos) << key << " in\n" << r.out;
}

}  // namespace
