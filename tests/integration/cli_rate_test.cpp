// `vfix run` for 10 s at 1 kHz, the foundation's acceptance run. Not
// RUN_SERIAL: it asserts the accounting only, which a loaded machine keeps;
// the rate a machine achieves is measured by `vfix bench`, alone.
#include <gtest/gtest.h>

#include <string>

#include "run_vfix.hpp"

namespace {

using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

// The acceptance run of the foundation. How many ticks a shared, noisy
// machine lets through is a measurement (reported in the note and
// in docs/benchmarks.md), not something a test can assert; what the test
// holds is the accounting: every deadline of the 10 s is either a tick that
// ran or a deadline counted as skipped, and the report carries the
// percentiles and the misses.
TEST(VfixCli, TenSecondsAtOneKilohertzAccountsForEveryDeadline) {
  const Result r = run("run --master sim_master --slave sim_slave --fixture wall --seconds 10 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  // json_number is -1 for a key the report lacks.
  const double ticks = json_number(r.out, "ticks");
  const double skipped = json_number(r.out, "skipped_deadlines");
  const double misses = json_number(r.out, "deadline_misses");
  ASSERT_GT(ticks, 0) << r.out;
  ASSERT_NE(skipped, -1) << "no skipped_deadlines in\n" << r.out;
  ASSERT_NE(misses, -1) << "no deadline_misses in\n" << r.out;
  EXPECT_NEAR(ticks + skipped, 10000, 1) << r.out;
  // Re-phasing: a tick misses at most once, and each miss but a last one
  // skips at least the deadline it overran.
  EXPECT_LE(misses, ticks) << r.out;
  EXPECT_LE(misses, skipped + 1) << r.out;
  for (const char* key : {"p50", "p99", "p999", "max", "deadline_misses", "jitter"})
    EXPECT_NE(r.out.find(std::string("\"") + key), std::string::npos) << key << " in\n" << r.out;
}

}  // namespace
