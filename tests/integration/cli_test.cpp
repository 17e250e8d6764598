// The `vfix` command as a user runs it: exit codes, messages, reports.
#include <gtest/gtest.h>

#include <string>

#include "run_vfix.hpp"

namespace {

using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

TEST(VfixCli, PluginsListsTheBundledPluginsWithParameters) {
  const Result r = run("plugins --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* name : {"\"sim_master\"", "\"sim_slave\"", "\"wall\""})
    EXPECT_NE(r.out.find(name), std::string::npos) << name << " missing in\n" << r.out;
  EXPECT_NE(r.out.find("\"N/m\""), std::string::npos) << "units are listed";
  const Result t = run("plugins");
  ASSERT_EQ(t.code, 0) << t.out;
  EXPECT_NE(t.out.find("wall"), std::string::npos);
}

TEST(VfixCli, TextReportNamesTheRateAndTheMisses) {
  const Result r = run("run --fixture wall --seconds 0.5 --rate 2000");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("misses"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("p99"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("wall"), std::string::npos) << r.out;
}

TEST(VfixCli, FreeRunReportsItsRate) {
  const Result r = run("run --fixture wall --seconds 0.3 --free-run --json");
  ASSERT_EQ(r.code, 0) << r.out;
  // What rate a shared machine gives is a measurement, not a test; the
  // report must say it ran free and give the rate it reached.
  EXPECT_NE(r.out.find("\"free_run\": true"), std::string::npos) << r.out;
  EXPECT_EQ(json_number(r.out, "target_rate_hz"), 0) << r.out;
  EXPECT_GT(json_number(r.out, "achieved_rate_hz"), 0) << r.out;
  EXPECT_GT(json_number(r.out, "ticks"), 1) << r.out;
}

TEST(VfixCli, UnknownPluginIsAnErrorWithASuggestion) {
  const Result r = run("run --fixture wal --seconds 0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no fixture plugin named 'wal' (did you mean 'wall'?)"), std::string::npos)
      << r.out;
}

TEST(VfixCli, UnknownOptionIsAnErrorWithASuggestion) {
  const Result r = run("run --secnds 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown option '--secnds' (did you mean '--seconds'?)"), std::string::npos)
      << r.out;
}

TEST(VfixCli, RateOutsideTheLoopRangeIsRefused) {
  const Result r = run("run --rate 50000 --seconds 0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("'--rate'"), std::string::npos) << r.out;
}

TEST(VfixCli, SetRejectsAValueOutsideItsRange) {
  const Result r = run("run --fixture wall --seconds 0.1 --set wall.stiffness=1e9");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("stiffness"), std::string::npos) << r.out;
}

TEST(VfixCli, SetAppliesAParameterWithAUnit) {
  const Result r = run("run --fixture wall --seconds 0.2 --set wall.stiffness=0.5N/mm --json");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(VfixCli, UnknownCommandIsAUsageError) {
  const Result r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown command 'frobnicate'"), std::string::npos) << r.out;
}

}  // namespace
