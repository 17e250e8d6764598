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

TEST(VfixCli, PluginsNameShowsOnlyThatPlugin) {
  const Result r = run("plugins wall");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.rfind("fixture wall ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("stiffness  real"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("sim_master"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("KIND"), std::string::npos) << "no summary table:\n" << r.out;
  const Result j = run("plugins wall sim_master --json");
  ASSERT_EQ(j.code, 0) << j.out;
  EXPECT_NE(j.out.find("\"sim_master\""), std::string::npos) << j.out;
  EXPECT_EQ(j.out.find("\"sim_slave\""), std::string::npos) << j.out;
  const Result u = run("plugins wal");
  EXPECT_EQ(u.code, 1) << u.out;
  EXPECT_NE(u.out.find("vfix plugins: no plugin named 'wal' (did you mean 'wall'?)"),
            std::string::npos)
      << u.out;
}

TEST(VfixCli, SetRejectsAValueOutsideItsRange) {
  const Result r = run("run --fixture wall --seconds 0.1 --set wall.stiffness=1e9N/m");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("wall.stiffness: 1000000000 N/m is outside [0, 5000] N/m"),
            std::string::npos)
      << r.out;
}

// The command line says what a script says (docs/dsl.md: "800 needs a unit").
TEST(VfixCli, SetRefusesABareNumberWhereTheParameterHasAUnit) {
  const Result r = run("run --fixture wall --seconds 0.1 --set wall.stiffness=800");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("vfix run: wall.stiffness: 800 needs a unit: a stiffness, e.g. 800 N/m"),
            std::string::npos)
      << r.out;
  const Result v = run("run --fixture wall --seconds 0.1 --set wall.point=0,0,5");
  EXPECT_EQ(v.code, 2) << v.out;
  EXPECT_NE(v.out.find("wall.point: (0, 0, 5) needs a unit: a length, e.g. (0, 0, 5) m"),
            std::string::npos)
      << v.out;
  const Result n = run("run --fixture wall --seconds 0.1 --set wall.stiffness=nan");
  EXPECT_EQ(n.code, 2) << n.out;
  EXPECT_NE(n.out.find("wall.stiffness: a number must be finite; nan is not a value"),
            std::string::npos)
      << n.out;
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
