// The RMS of the registration report (cli/nearest_points.hpp) on the
// register room's KD-tree, against all pairs: tiny and repeated sets
// included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "cli/nearest_points.hpp"

namespace {

vfix::reg::Points to_matrix(const std::vector<Eigen::Vector3d>& v) {
  vfix::reg::Points m(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return m;
}

TEST(NearestPoints, MatchesAllPairs) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n : {1, 2, 7, 100, 1000}) {
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
    if (n > 2) p.push_back(p[0]);  // a repeat: ties between equal points
    const vfix::reg::KdTree tree(to_matrix(p));
    std::vector<Eigen::Vector3d> queries;
    double sum = 0;
    for (int q = 0; q < 200; ++q) {
      const Eigen::Vector3d x(2 * u(rng), 2 * u(rng), 2 * u(rng));
      double best = 1e300;
      for (const auto& y : p) best = std::min(best, (y - x).squaredNorm());
      EXPECT_DOUBLE_EQ(tree.nearest(x).d2, best) << n;
      queries.push_back(x);
      sum += best;
    }
    EXPECT_DOUBLE_EQ(vfix::cli::rms_to_nearest(queries, tree), std::sqrt(sum / 200.0)) << n;
  }
  const vfix::reg::KdTree origin(to_matrix({Eigen::Vector3d::Zero()}));
  EXPECT_DOUBLE_EQ(vfix::cli::rms_to_nearest({Eigen::Vector3d(3, 4, 0)}, origin), 5.0);
  EXPECT_EQ(vfix::cli::rms_to_nearest({}, origin), 0.0);
  // The report never builds a tree on no points (a set has at least 3).
  EXPECT_THROW(vfix::reg::KdTree(vfix::reg::Points(0, 3)), std::invalid_argument);
}

}  // namespace
