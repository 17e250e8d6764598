// The exploration chain on the bench-like simulator (docs/simulator.md, "The
// bench-like profile"): `vfix run scripts/explore_bench.vfx --sim-time`
// explores the bench tissue (Deformation::phantom_bench, outside the surface
// field's family; a 20 % stiffness field) through a lubricated, sliding
// contact with a drifting sensor, at the paper's 0.7 N, and update(...)
// registers and carries the path. It records the registration's and the
// updated curve's numbers against the truth (assets/ablation-path-deformed-
// bench.csv) and asserts only that the chain ran and its numbers are sane:
// the bench-like profile is where vfix's results may honestly be worse than
// the easy profile's (explore_e2e_test keeps the issue-7 targets there).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/curve_csv.hpp"
#include "run_vfix.hpp"

namespace {

using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

const std::string kAssets = VFIX_ASSETS;
const std::string kScripts = VFIX_SCRIPTS;

// RMS and largest distance from each truth point to the polyline.
struct Distance {
  double rms = 0, max = 0;
};
Distance to_polyline(const std::vector<vfix::geometry::Vec3>& truth, const std::vector<vfix::geometry::Vec3>& line) {
  Distance d;
  double sum = 0;
  for (const vfix::geometry::Vec3& p : truth) {
    double best = INFINITY;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const vfix::geometry::Vec3 a = line[i], b = line[i + 1];
      const double len2 = (b - a).squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
    sum += best * best;
    d.max = std::max(d.max, best);
  }
  d.rms = std::sqrt(sum / static_cast<double>(truth.size()));
  return d;
}

TEST(ExploreBenchEndToEnd, TheChainRunsOnTheBenchLikeSimulatorAndItsNumbersAreRecorded) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("vfix-bench-e2e-" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const Result r = run("run " + kScripts + "/explore_bench.vfx --sim-time --no-rt --json --save-models " +
                       out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_NE(r.out.find("\"updates\""), std::string::npos) << r.out;
  const double rms_after = json_number(r.out, "rms_after_m");
  const double rms_before = json_number(r.out, "rms_before_m");
  const double field_rms = json_number(r.out, "field_rms_m");
  const double contacts = json_number(r.out, "contacts");
  const double points = json_number(r.out, "explore_points");
  // The quality gate (issue 20) must have trusted the update and swapped it
  // in; a refusal saves no path (the stderr line says which finding fired).
  const std::size_t line = r.out.find("vfix: update(");
  ASSERT_NE(r.out.find("\"swapped\": true"), std::string::npos)
      << (line == std::string::npos ? r.out : r.out.substr(line, r.out.find('\n', line) - line));

  vfix::geometry::CurveCsvOptions mm;
  const auto truth = vfix::geometry::read_curve_csv(kAssets + "/ablation-path-deformed-bench.csv", mm);
  const auto apriori = vfix::geometry::read_curve_csv(kAssets + "/ablation-path.csv", mm);
  const auto updated = vfix::geometry::read_curve_csv((out / "path.csv").string(), mm);
  ASSERT_GT(updated.points.size(), 10u);
  const Distance upd = to_polyline(truth.points, updated.points);
  const Distance pri = to_polyline(truth.points, apriori.points);

  std::printf("bench-like exploration: %.0f contact samples, %.0f contact points after thinning\n",
              contacts, points);
  std::printf("registration RMS: %.4f mm before, %.4f mm after (surface field residual %.4f mm)\n",
              rms_before * 1e3, rms_after * 1e3, field_rms * 1e3);
  std::printf("updated curve vs the true deformed curve: RMS %.4f mm, max %.4f mm "
              "(the a-priori curve: RMS %.4f mm, max %.4f mm)\n",
              upd.rms * 1e3, upd.max * 1e3, pri.rms * 1e3, pri.max * 1e3);
  ::testing::Test::RecordProperty("contacts", std::to_string(contacts));
  ::testing::Test::RecordProperty("explore_points", std::to_string(points));
  ::testing::Test::RecordProperty("rms_before_mm", std::to_string(rms_before * 1e3));
  ::testing::Test::RecordProperty("rms_after_mm", std::to_string(rms_after * 1e3));
  ::testing::Test::RecordProperty("field_rms_mm", std::to_string(field_rms * 1e3));
  ::testing::Test::RecordProperty("updated_curve_rms_mm", std::to_string(upd.rms * 1e3));
  ::testing::Test::RecordProperty("updated_curve_max_mm", std::to_string(upd.max * 1e3));
  ::testing::Test::RecordProperty("apriori_curve_rms_mm", std::to_string(pri.rms * 1e3));

  // Sanity only: the scan touched the tissue, the registration moved the
  // model onto the contacts, and the carried curve is still on the phantom
  // (within the few millimetres the deformation moves it), not lost.
  EXPECT_GT(contacts, 1000);
  EXPECT_GT(points, 100);
  EXPECT_GT(rms_after, 0.0);
  EXPECT_LT(rms_after, rms_before);
  EXPECT_LT(rms_after, 1e-3);
  EXPECT_NE(r.out.find("\"verdict\": \"trustworthy\""), std::string::npos) << r.out;
  EXPECT_EQ(json_number(r.out, "updates_refused"), 0) << r.out;
  EXPECT_LT(upd.rms, 5e-3);
  EXPECT_LT(upd.max, 10e-3);
  std::filesystem::remove_all(out);
}

}  // namespace
