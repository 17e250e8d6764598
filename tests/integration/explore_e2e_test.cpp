// The paper's sections 3 and 4 end to end, as a user runs them: `vfix run
// scripts/explore.vfx --sim-time` explores the deformed simulated phantom
// under force control, update(...) registers the a-priori model to the
// exploration by CPD and carries the ablation path along, and the run saves
// the updated models. The simulator's deformation is known exactly
// (sim::Deformation::phantom_default, which made the "tissue" asset), so
// the updated path is compared with the truth: D applied to the a-priori
// path. Targets (issue 7, with the simulator's default sensor noise):
// registration RMS <= 0.25 mm, updated-curve RMS error <= 0.5 mm.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "geometry/curve_csv.hpp"
#include "run_vfix.hpp"
#include "sim/deformation.hpp"

namespace {

using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

const std::string kAssets = VFIX_ASSETS;
const std::string kScripts = VFIX_SCRIPTS;

TEST(ExploreEndToEnd, TheUpdatedPathMatchesTheTrueDeformation) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("vfix-e2e-" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const Result r = run("run " + kScripts + "/explore.vfx --sim-time --no-rt --json --save-models " +
                       out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_NE(r.out.find("\"updates\""), std::string::npos) << r.out;
  const double rms_after = json_number(r.out, "rms_after_m");
  const double rms_before = json_number(r.out, "rms_before_m");
  std::printf("registration RMS: %.4f mm before, %.4f mm after\n", rms_before * 1e3,
              rms_after * 1e3);
  EXPECT_LE(rms_after, 0.25e-3) << r.out;
  EXPECT_LT(rms_after, 0.5 * rms_before) << r.out;
  // The quality gate (issue 20) trusted the update and swapped it in: a
  // refusal would leave the a-priori path in --save-models' directory.
  EXPECT_NE(r.out.find("\"swapped\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"verdict\": \"trustworthy\""), std::string::npos) << r.out;
  EXPECT_EQ(json_number(r.out, "updates_refused"), 0) << r.out;

  // The updated path against the truth.
  vfix::geometry::CurveCsvOptions mm;
  const auto apriori = vfix::geometry::read_curve_csv(kAssets + "/ablation-path.csv", mm);
  const auto updated = vfix::geometry::read_curve_csv((out / "path.csv").string(), mm);
  ASSERT_GT(updated.points.size(), 10u);
  const vfix::sim::Deformation truth = vfix::sim::Deformation::phantom_default();
  // RMS over the a-priori path's points of the distance from D(c) to the
  // updated polyline (the updated curve is resampled: compare to the line).
  auto distance_to_polyline = [&](const vfix::Vec3& p) {
    double best = INFINITY;
    for (std::size_t i = 0; i + 1 < updated.points.size(); ++i) {
      const vfix::Vec3 a = updated.points[i], b = updated.points[i + 1];
      const double len2 = (b - a).squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
    return best;
  };
  double sum = 0, worst = 0, before = 0;
  for (const vfix::Vec3& c : apriori.points) {
    const vfix::Vec3 d = truth.apply(c);
    const double e = distance_to_polyline(d);
    sum += e * e;
    worst = std::max(worst, e);
    before += (d - c).squaredNorm();
  }
  const double n = static_cast<double>(apriori.points.size());
  const double rms = std::sqrt(sum / n);
  std::printf("updated-curve error: RMS %.4f mm, max %.4f mm (the a-priori path: RMS %.4f mm)\n",
              rms * 1e3, worst * 1e3, std::sqrt(before / n) * 1e3);
  EXPECT_LE(rms, 0.5e-3);
  std::filesystem::remove_all(out);
}

}  // namespace
