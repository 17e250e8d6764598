// The registration benchmark's summary, goals and figures
// (engine/regbench/runner.hpp, plots.hpp) on results made up here, so that
// each figure has a known answer: the ratio leaves out the cases with a
// near-zero a-priori outside error and judges them by the absolute excess;
// every goal flips at its threshold; time is judged only under the goal's
// conditions; the figures draw each method in its colour where its values
// are, the rule lines, and a heat table whose cells are the success rates.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "regbench/plots.hpp"
#include "regbench/runner.hpp"

namespace vfix::regbench {
namespace {

// One made-up result: e_in, e_out, e0_out in mm, seconds.
CaseResult result(int index, Method m, double e_in, double e_out, double e0_out, double seconds = 0.5,
                  bool trustworthy = true) {
  CaseResult r;
  r.spec.index = index;
  r.spec.family = kFamilies[index % 5];
  r.method = m;
  r.judgement.after.in.rms = e_in * 1e-3;
  r.judgement.before.in.rms = 2e-3;
  r.judgement.after.out.rms = e_out * 1e-3;
  r.judgement.before.out.rms = e0_out * 1e-3;
  r.judgement.out_ratio = e0_out > 0 ? e_out / e0_out : 0;
  const SuccessRule rule;
  r.judgement.success = r.judgement.after.in.rms <= rule.max_in &&
                        r.judgement.after.out.rms <= r.judgement.before.out.rms + rule.outside_tolerance;
  r.seconds = seconds;
  r.trustworthy = trustworthy;
  return r;
}

TEST(RegbenchSummary, TheRatioLeavesOutNearZeroPriorsAndTheirExcessIsJudgedAbsolutely) {
  std::vector<CaseResult> rs;
  for (int i = 0; i < 20; ++i) rs.push_back(result(i, Method::surface, 0.3, 2.0, 2.0));
  rs.push_back(result(20, Method::surface, 0.3, 2.2, 2.0));   // ratio 1.1: the goal's edge
  rs.push_back(result(21, Method::surface, 0.3, 0.09, 0.05));  // e0_out < 0.1 mm: ratio 1.8, excess 0.04 mm
  rs.push_back(result(22, Method::rigid, 3.0, 9.0, 1.0, 2.5, true));  // another method: not counted
  const MethodSummary s = summarise(rs, Method::surface);
  EXPECT_EQ(s.cases, 22);
  EXPECT_EQ(s.ratio_cases, 21);
  EXPECT_NEAR(s.ratio_max, 1.1, 1e-12);
  EXPECT_EQ(s.small_cases, 1);
  EXPECT_NEAR(s.small_excess_max, 0.04, 1e-9);
  EXPECT_NEAR(s.e_in_median, 0.3, 1e-12);
  EXPECT_EQ(s.successes, 21);  // case 20 is 0.2 mm worse outside
  EXPECT_EQ(s.misled, 1);
  BenchOptions o;
  o.methods = {Method::surface, Method::rigid};
  GoalCheck g = check_goals(s, o);
  EXPECT_EQ(g.success, Verdict::met);  // 21/22 = 95.5 %
  EXPECT_EQ(g.e_in, Verdict::met);
  EXPECT_EQ(g.outside, Verdict::met);
  EXPECT_EQ(g.time, Verdict::not_judged);  // --jobs 2, mixed points
  EXPECT_FALSE(g.all_met());

  // Each goal flips past its threshold.
  rs.push_back(result(23, Method::surface, 0.3, 0.2, 0.05));  // 0.15 mm worse where e0_out ~ 0
  EXPECT_EQ(check_goals(summarise(rs, Method::surface), o).outside, Verdict::not_met);
  rs.pop_back();
  rs.push_back(result(23, Method::surface, 0.3, 2.3, 2.0));  // ratio 1.15
  EXPECT_EQ(check_goals(summarise(rs, Method::surface), o).outside, Verdict::not_met);
  EXPECT_EQ(check_goals(summarise(rs, Method::surface), o).success, Verdict::not_met);  // 21/23 = 91 %
  rs.pop_back();
  for (int i = 0; i < 30; ++i) rs.push_back(result(30 + i, Method::surface, 0.6, 2.0, 2.0));
  EXPECT_EQ(check_goals(summarise(rs, Method::surface), o).e_in, Verdict::not_met);  // median 0.6 mm

  // Time: judged on the p95 under the goal's conditions only.
  o.jobs = 1;
  o.case_options.points = kTimingPoints;
  std::vector<CaseResult> timed;
  for (int i = 0; i < 20; ++i) timed.push_back(result(i, Method::nicp, 0.3, 1, 1, i < 19 ? 1.0 : 9.0));
  EXPECT_EQ(check_goals(summarise(timed, Method::nicp), o).time, Verdict::met);  // one slow case in 20: p95 1.4 s
  timed.push_back(result(20, Method::nicp, 0.3, 1, 1, 9.0));
  timed.push_back(result(21, Method::nicp, 0.3, 1, 1, 9.0));
  EXPECT_EQ(check_goals(summarise(timed, Method::nicp), o).time, Verdict::not_met);
  const std::string report = format_report(timed, [&] {
    BenchOptions t = o;
    t.methods = {Method::nicp};
    return t;
  }());
  EXPECT_NE(report.find("goals (nicp): success 100 %: met; median e_in 0.30 mm: met;"), std::string::npos) << report;
  EXPECT_NE(report.find("time p95 9.00 s (max 9.00 s, cpu p95 0.00 s): NOT met"), std::string::npos) << report;
}

size_t count_colour(const study::RgbImage& img, uint32_t colour) {
  size_t n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += img.at(x, y) == colour;
  return n;
}

// The rows of the image where a colour occurs left of x_end, top to bottom.
std::vector<int> rows_with(const study::RgbImage& img, uint32_t colour, int x_end) {
  std::vector<int> rows;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < x_end; ++x)
      if (img.at(x, y) == colour) {
        rows.push_back(y);
        break;
      }
  return rows;
}

TEST(RegbenchPlots, EachMethodIsDrawnInItsColourWhereItsValuesAre) {
  // 100 cases: surface at 0.3 mm everywhere, cpd at 20 mm in the region and
  // 10 x worse outside; identity at 2 mm, its e_out the prior.
  std::vector<CaseResult> rs;
  for (int i = 0; i < 100; ++i) {
    rs.push_back(result(i, Method::identity, 2.0, 1.0, 1.0, 0));
    rs.push_back(result(i, Method::surface, 0.3, 0.9, 1.0));
    rs.push_back(result(i, Method::cpd, 20.0, 10.0, 1.0, 1.5, false));
  }
  BenchOptions o;
  o.methods = {Method::identity, Method::surface, Method::cpd};
  const study::RgbImage in = plot_in_region(rs, o);
  ASSERT_GT(in.width, 1000);
  // The log axis: 0.3 mm sits far below 20 mm, 2 mm in between. The plot
  // area only: the legend (250 px and the margin, on the right) repeats the
  // colours.
  const int x_end = in.width - 270;
  const std::vector<int> s = rows_with(in, method_colour(Method::surface), x_end),
                         c = rows_with(in, method_colour(Method::cpd), x_end),
                         id = rows_with(in, method_colour(Method::identity), x_end);
  ASSERT_FALSE(s.empty());
  ASSERT_FALSE(c.empty());
  ASSERT_FALSE(id.empty());
  // The points and the median line of a method share its rows: the lowest of each.
  EXPECT_GT(s.back(), id.back());
  EXPECT_GT(id.back(), c.back());
  // log10(2/0.3) : log10(20/2) of the plot's height, within a few pixels.
  const double k = (s.back() - id.back()) / static_cast<double>(id.back() - c.back());
  EXPECT_NEAR(k, std::log10(2 / 0.3) / std::log10(20 / 2.0), 0.08);

  const study::RgbImage out = plot_outside(rs, o);
  EXPECT_EQ(count_colour(out, method_colour(Method::identity)), 0u);  // 1 by definition: not drawn
  EXPECT_GT(count_colour(out, method_colour(Method::cpd)), 200u);

  const study::RgbImage heat = plot_success(rs, o);
  // Surface succeeds everywhere (green), identity and cpd nowhere (red):
  // the cells are solid fills of the scale's ends.
  EXPECT_GT(count_colour(heat, 0x1A9850), 6u * 100 * 40);    // 6 rows x a cell
  EXPECT_GT(count_colour(heat, 0xD73027), 2u * 6 * 100 * 40);

  const auto dir = std::filesystem::temp_directory_path() / ("vfix-regbench-plots-" + std::to_string(::getpid()));
  std::string error;
  std::vector<std::filesystem::path> written;
  ASSERT_TRUE(write_plots(dir, rs, o, &error, &written)) << error;
  ASSERT_EQ(written.size(), 3u);
  for (const auto& p : written) {
    EXPECT_GT(std::filesystem::file_size(p), 2000u) << p;
    std::ifstream f(p, std::ios::binary);
    char sig[4] = {};
    f.read(sig, 4);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG") << p;
  }
  std::filesystem::remove_all(dir);
  // A directory that cannot be made: a sentence naming it.
  EXPECT_FALSE(write_plots("/proc/no/such/dir", rs, o, &error));
  EXPECT_NE(error.find("/proc/no/such/dir"), std::string::npos) << error;
}

}  // namespace
}  // namespace vfix::regbench
