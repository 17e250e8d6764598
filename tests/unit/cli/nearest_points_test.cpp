// NearestPoints (cli/nearest_points.hpp), the KD-tree of the RMS report,
// against all pairs: empty, tiny and repeated sets included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "cli/nearest_points.hpp"

namespace {

TEST(NearestPoints, MatchesAllPairs) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n : {0, 1, 2, 7, 100, 1000}) {
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
    if (n > 2) p.push_back(p[0]);  // a repeat: ties between equal points
    const vfix::cli::NearestPoints tree(p);
    for (int q = 0; q < 200; ++q) {
      const Eigen::Vector3d x(2 * u(rng), 2 * u(rng), 2 * u(rng));
      double best = 1e300;
      for (const auto& y : p) best = std::min(best, (y - x).squaredNorm());
      if (p.empty()) EXPECT_TRUE(std::isinf(tree.distance2(x)));
      else EXPECT_DOUBLE_EQ(tree.distance2(x), best) << n;
    }
  }
  EXPECT_DOUBLE_EQ(vfix::cli::rms_to_nearest({Eigen::Vector3d(3, 4, 0)},
                                             vfix::cli::NearestPoints({Eigen::Vector3d::Zero()})),
                   5.0);
}

}  // namespace
