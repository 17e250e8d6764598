// The `vfix` command as a user runs it: exit codes, messages, reports.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <regex>
#include <string>
#include <sys/wait.h>

namespace {

struct Result {
  int code;
  std::string out;  // stdout and stderr together
};

Result run(const std::string& args) {
  const std::string cmd = std::string(VFIX_BINARY) + " " + args + " 2>&1";
  Result r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return -1;
  return std::stod(m[1]);
}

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

TEST(VfixCli, TenSecondsAtOneKilohertzReportsTicksPercentilesAndMisses) {
  const Result r = run("run --master sim_master --slave sim_slave --fixture wall --seconds 10 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GE(json_number(r.out, "ticks"), 9990) << r.out;
  for (const char* key : {"p50", "p99", "p999", "max", "deadline_misses", "jitter"})
    EXPECT_NE(r.out.find(std::string("\"") + key), std::string::npos) << key << " in\n" << r.out;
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
  // Back-to-back ticks of simulated devices go well past the 1 kHz default.
  EXPECT_GT(json_number(r.out, "achieved_rate_hz"), 1000) << r.out;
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
