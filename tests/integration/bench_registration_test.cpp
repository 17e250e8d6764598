// `vfix bench registration` (engine/regbench, engine/cli/cmd_bench_registration.cpp):
// the table and JSON come out, a case replays to the same figures, cases
// run two at a time give the figures of one at a time, --plots writes its
// three PNGs, the goals are printed per method, bad options are refused,
// and today's plain non-rigid CPD fails a partial scan the way the issue
// reports (the organ pulled onto the patch: outside error far above the a
// priori's).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <unistd.h>

#include "run_vfix.hpp"

namespace vfix::test {
namespace {

// Small organs (1 280 triangles) and 500 points: a second in the sanitizer
// build too. The full-size cases are the benchmark's, not CI's.
const std::string kSmall = " --mesh-level 3 --points 500";

std::vector<double> all_numbers(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::vector<double> v;
  for (auto it = std::sregex_iterator(json.begin(), json.end(), re); it != std::sregex_iterator(); ++it) {
    v.push_back(std::stod((*it)[1]));
  }
  return v;
}

TEST(BenchRegistration, ACaseReplaysToTheSameFiguresAndPlainCpdFailsIt) {
  // Case 2: an indentation of the liver, 37 % of its surface scanned.
  const Result a = run("bench registration --case 2 --methods cpd,surface --json --quiet" + kSmall);
  ASSERT_EQ(a.code, 0) << a.out;
  const Result b = run("bench registration --case 2 --methods cpd,surface --json --quiet" + kSmall);
  ASSERT_EQ(b.code, 0) << b.out;
  const std::vector<double> e_in = all_numbers(a.out, "e_in_mm"), e_out = all_numbers(a.out, "e_out_mm"),
                            e0_out = all_numbers(a.out, "e0_out_mm");
  ASSERT_EQ(e_in.size(), 2u) << a.out;
  EXPECT_EQ(e_in, all_numbers(b.out, "e_in_mm"));
  EXPECT_EQ(e_out, all_numbers(b.out, "e_out_mm"));
  EXPECT_NE(a.out.find("\"method\": \"cpd\", \"success\": false"), std::string::npos) << a.out;
  EXPECT_GT(e_out[0], e0_out[0] + 5.0);  // mm: the unscanned side dragged far from where it was
  EXPECT_NE(a.out.find("\"method\": \"surface\""), std::string::npos);
  const Result id = run("bench registration --case 2 --methods identity --json --quiet" + kSmall);
  ASSERT_EQ(id.code, 0) << id.out;
  EXPECT_EQ(all_numbers(id.out, "e_in_mm"), all_numbers(id.out, "e0_in_mm"));
  EXPECT_EQ(all_numbers(id.out, "e_out_mm"), all_numbers(id.out, "e0_out_mm"));
}

// A PNG's width and height from its IHDR chunk; {0, 0} if it is not one.
std::pair<uint32_t, uint32_t> png_size(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  unsigned char h[24] = {};
  f.read(reinterpret_cast<char*>(h), sizeof h);
  if (!f || h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return {0, 0};
  const auto be = [&](int at) {
    return (uint32_t{h[at]} << 24) | (uint32_t{h[at + 1]} << 16) | (uint32_t{h[at + 2]} << 8) | h[at + 3];
  };
  return {be(16), be(20)};
}

TEST(BenchRegistration, CasesTwoAtATimeGiveTheFiguresOfOneAtATimeAndThePlots) {
  // Two rigid starts at once (NLopt's generator is seeded per start).
  const std::string cmd = "bench registration --cases 2 --methods identity,rigid --threads 1 --json --quiet" + kSmall;
  const auto dir = std::filesystem::temp_directory_path() / ("vfix-bench-reg-plots-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const Result two = run(cmd + " --jobs 2 --plots " + dir.string());
  ASSERT_EQ(two.code, 0) << two.out;
  const Result one = run(cmd + " --jobs 1");
  ASSERT_EQ(one.code, 0) << one.out;
  const std::vector<double> e_in = all_numbers(two.out, "e_in_mm");
  ASSERT_EQ(e_in.size(), 4u) << two.out;
  EXPECT_EQ(e_in, all_numbers(one.out, "e_in_mm"));
  EXPECT_EQ(all_numbers(two.out, "e_out_mm"), all_numbers(one.out, "e_out_mm"));
  // The starts agree bit for bit, and they moved the model: rigid weighed
  // its start against the a-priori pose (case 0 is a bend, on which it keeps
  // the a-priori pose, so its e_in is the a priori's).
  const std::vector<double> start_cost = all_numbers(two.out, "start_cost_mm2");
  ASSERT_EQ(start_cost.size(), 4u) << two.out;
  EXPECT_EQ(start_cost, all_numbers(one.out, "start_cost_mm2"));
  EXPECT_GT(start_cost[1], 0);  // case 0: identity, rigid
  EXPECT_GT(start_cost[3], 0);
  EXPECT_GT(all_numbers(two.out, "placement_cost_ratio")[1], 0);
  // In case order, whatever finished first.
  EXPECT_EQ(all_numbers(two.out, "case"), (std::vector<double>{0, 0, 1, 1}));
  EXPECT_NE(two.out.find("\"jobs\": 2"), std::string::npos);
  for (const char* name : {"registration-bench-in.png", "registration-bench-out.png", "registration-bench-success.png"}) {
    const auto p = dir / name;
    ASSERT_TRUE(std::filesystem::exists(p)) << p;
    EXPECT_GT(std::filesystem::file_size(p), 2000u) << p;  // drawn, not a blank canvas
    const auto [w, h] = png_size(p);
    EXPECT_GE(w, 500u) << p;
    EXPECT_GE(h, 300u) << p;
  }
  std::filesystem::remove_all(dir);
}

TEST(BenchRegistration, PrintsTheTableAndRefusesBadOptions) {
  const Result r = run("bench registration --cases 1 --methods identity,cpd_rigid --quiet" + kSmall);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| cpd_rigid | 1 |"), std::string::npos) << r.out;
  // The reference: the a-priori model, whose e_in is the a priori's by definition.
  EXPECT_NE(r.out.find("| identity | 1 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Success per family"), std::string::npos) << r.out;
  // The goals, per method; time only under the goal's conditions.
  EXPECT_NE(r.out.find("goals (cpd_rigid): success "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not judged (run --timing)"), std::string::npos) << r.out;
  EXPECT_EQ(run("bench registration --timing --jobs 2").code, 2);
  EXPECT_EQ(run("bench registration --jobs 0").code, 2);
  // A plot directory that cannot be made fails before the run, naming it.
  const Result plots = run("bench registration --plots /proc/no/such/dir");
  EXPECT_EQ(plots.code, 1);
  EXPECT_NE(plots.out.find("cannot create directory '/proc/no/such/dir'"), std::string::npos) << plots.out;
  const Result bad = run("bench registration --methods surfce");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("'surfce' is not one of"), std::string::npos) << bad.out;
  EXPECT_EQ(run("bench registration --cases 0").code, 2);
  EXPECT_EQ(run("bench registration extra").code, 2);
  EXPECT_EQ(run("bench registration --mesh-level 9").code, 2);
}

}  // namespace
}  // namespace vfix::test
