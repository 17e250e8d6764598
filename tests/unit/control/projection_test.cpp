// The motion/force projection of eq. (1), Fig. 3: hand-computed cases,
// the projector identities on random N, rank-deficient N.
#include "control/projection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace vfix::control {
namespace {

constexpr double kTol = 1e-12;

void expect_near(const Mat3& a, const Mat3& b, double tol = kTol) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << "a =\n" << a << "\nb =\n" << b;
}

MotionForceProjection of(std::vector<Vec3> columns) {
  return make_projection(std::span<const Vec3>(columns.data(), columns.size()));
}

TEST(ControlProjection, NdAlongZIsDiag001) {
  const auto p = make_projection(Vec3::UnitZ());
  EXPECT_EQ(p.rank, 1);
  EXPECT_EQ(p.dropped, 0);
  expect_near(p.omega_W, Vec3(0, 0, 1).asDiagonal().toDenseMatrix());
  expect_near(p.omega_bar_W(), Vec3(1, 1, 0).asDiagonal().toDenseMatrix());
}

TEST(ControlProjection, NonUnitAndNegativeNdGiveTheSameProjector) {
  // Omega = N (N^T N)^-1 N^T is invariant to scaling N: 3 n n^T / 3.
  expect_near(make_projection(Vec3(0, 0, -3)).omega_W, make_projection(Vec3::UnitZ()).omega_W);
  // A tilted n = (1,1,0)/sqrt2: n n^T by hand.
  Mat3 expected;
  expected << 0.5, 0.5, 0, 0.5, 0.5, 0, 0, 0, 0;
  expect_near(make_projection(Vec3(2, 2, 0)).omega_W, expected, 1e-15);
}

TEST(ControlProjection, TwoColumnsGiveThePlanesProjector) {
  // span{x, x + y} is the xy plane: diag(1, 1, 0).
  expect_near(of({Vec3::UnitX(), Vec3(1, 1, 0)}).omega_W,
              Vec3(1, 1, 0).asDiagonal().toDenseMatrix());
  // span{(1,0,1), y}: the plane with normal m = (1,0,-1)/sqrt2, I - m m^T.
  const auto p = of({Vec3(1, 0, 1), Vec3::UnitY()});
  EXPECT_EQ(p.rank, 2);
  Mat3 expected;
  expected << 0.5, 0, 0.5, 0, 1, 0, 0.5, 0, 0.5;
  expect_near(p.omega_W, expected, 1e-15);
}

TEST(ControlProjection, ThreeIndependentColumnsGiveIdentity) {
  const auto p = of({Vec3(1, 2, 0), Vec3(0, 1, 1), Vec3(1, 0, 3)});
  EXPECT_EQ(p.rank, 3);
  expect_near(p.omega_W, Mat3::Identity());
}

TEST(ControlProjection, RandomNMatchesFormulaAndIsAnOrthogonalProjector) {
  std::mt19937_64 rng(20161);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int r = 1 + trial % 3;
    Eigen::Matrix<double, 3, Eigen::Dynamic> N(3, r);
    std::vector<Vec3> cols;
    for (int j = 0; j < r; ++j) {
      const Vec3 c(g(rng), g(rng), g(rng));
      N.col(j) = c;
      cols.push_back(c);
    }
    const auto p = of(cols);
    ASSERT_EQ(p.rank, r);
    const Mat3 formula = N * (N.transpose() * N).inverse() * N.transpose();
    expect_near(p.omega_W, formula, 1e-9);
    expect_near(p.omega_W * p.omega_W, p.omega_W, 1e-12);            // idempotent
    expect_near(p.omega_W.transpose(), p.omega_W, 0.0);              // symmetric, exactly
    EXPECT_NEAR(p.omega_W.trace(), static_cast<double>(r), 1e-12);   // rank = trace
    expect_near(p.omega_W * p.omega_bar_W(), Mat3::Zero(), 1e-12);   // complementary
    for (int j = 0; j < r; ++j) {
      EXPECT_LE((p.omega_W * N.col(j) - N.col(j)).norm(), 1e-12 * N.col(j).norm());
    }
  }
}

TEST(ControlProjection, RankDeficientNDropsDependentColumns) {
  const Vec3 n = Vec3(1, -2, 2) / 3.0;
  // Parallel columns: rank 1, Omega = n n^T (what N (N^T N)^-1 N^T cannot
  // give: N^T N is singular).
  auto p = of({n, -2.0 * n});
  EXPECT_EQ(p.rank, 1);
  EXPECT_EQ(p.dropped, 1);
  expect_near(p.omega_W, n * n.transpose(), 1e-15);
  // Three columns in a plane: rank 2, the plane's projector.
  p = of({Vec3::UnitX(), Vec3::UnitY(), Vec3(1, 1, 0)});
  EXPECT_EQ(p.rank, 2);
  EXPECT_EQ(p.dropped, 1);
  expect_near(p.omega_W, Vec3(1, 1, 0).asDiagonal().toDenseMatrix());
  // Nearly dependent (1e-9 rad apart): dropped, finite, still a projector.
  p = of({Vec3::UnitX(), Vec3(1, 1e-9, 0)});
  EXPECT_EQ(p.rank, 1);
  EXPECT_TRUE(p.omega_W.allFinite());
  expect_near(p.omega_W, Vec3(1, 0, 0).asDiagonal().toDenseMatrix());
  // Just independent (1e-3 rad): kept, and the projector is exact.
  p = of({Vec3::UnitX(), Vec3(1, 1e-3, 0)});
  EXPECT_EQ(p.rank, 2);
  expect_near(p.omega_W, Vec3(1, 1, 0).asDiagonal().toDenseMatrix(), 1e-12);
  // A fourth column in R^3 is always dependent.
  p = of({Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3(1, 1, 1)});
  EXPECT_EQ(p.rank, 3);
  EXPECT_EQ(p.dropped, 1);
  expect_near(p.omega_W, Mat3::Identity());
}

TEST(ControlProjection, ZeroTinyHugeAndNonFiniteColumns) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  auto p = make_projection(Vec3::Zero());
  EXPECT_EQ(p.rank, 0);
  expect_near(p.omega_W, Mat3::Zero(), 0.0);
  expect_near(p.omega_bar_W(), Mat3::Identity(), 0.0);
  p = of({});
  EXPECT_EQ(p.rank, 0);
  // Scale does not matter, even at the ends of the double range.
  expect_near(make_projection(Vec3(0, 0, 1e-300)).omega_W, Vec3(0, 0, 1).asDiagonal().toDenseMatrix());
  expect_near(make_projection(Vec3(0, 0, 1e300)).omega_W, Vec3(0, 0, 1).asDiagonal().toDenseMatrix());
  // Non-finite columns are dropped, never propagated.
  p = of({Vec3(nan, 0, 0), Vec3(0, inf, 0), Vec3::UnitZ()});
  EXPECT_EQ(p.rank, 1);
  EXPECT_EQ(p.dropped, 2);
  EXPECT_TRUE(p.omega_W.allFinite());
  expect_near(p.omega_W, Vec3(0, 0, 1).asDiagonal().toDenseMatrix());
  // Finite components whose squared norm overflows are still a direction.
  p = make_projection(Vec3(1e300, 1e300, 0));
  EXPECT_EQ(p.rank, 1);
  Mat3 expected;
  expected << 0.5, 0.5, 0, 0.5, 0.5, 0, 0, 0, 0;
  expect_near(p.omega_W, expected, 1e-15);
}

}  // namespace
}  // namespace vfix::control
