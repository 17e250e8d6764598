// The known deformation that makes the "real" phantom from the a-priori one:
// the identity is the identity, the Jacobian is the derivative, and the
// default preset is smooth, invertible and of the paper's few millimetres on
// the shipped phantom.
#include "sim/deformation.hpp"

#include "geometry/phantom_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace vfix::sim {
namespace {

void bounding_box(const geometry::TriangleMesh& m, Vec3& lo, Vec3& hi) {
  lo = hi = m.vertices.front();
  for (const Vec3& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

// Points on an n^3 grid over [lo, hi].
template <class F>
void on_grid(const Vec3& lo, const Vec3& hi, int n, F&& f) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 s(i / (n - 1.0), j / (n - 1.0), k / (n - 1.0));
        f(Vec3(lo + s.cwiseProduct(hi - lo)));
      }
}

TEST(Deformation, IdentityPresetIsTheIdentityBitForBit) {
  const Deformation id = Deformation::identity();
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(0.0123, -0.0456, 0.0789), Vec3(1e-9, 3.0, -2.0)}) {
    EXPECT_EQ(id.apply(p), p);
    EXPECT_EQ(id.jacobian(p), Mat3::Identity());
  }
  // A zero angle is no rotation whatever the axis.
  Deformation d;
  d.axis_W = Vec3(1, 2, 3);
  EXPECT_EQ(d.rotation(), Mat3::Identity());
}

TEST(Deformation, JacobianIsTheDerivative) {
  const Deformation d = Deformation::phantom_default();
  const double h = 1e-6;  // m; central differences err by O(h^2 |D'''|)
  double worst = 0.0;
  on_grid(Vec3(-0.01, -0.01, -0.005), Vec3(0.07, 0.07, 0.025), 7, [&](const Vec3& p) {
    Mat3 fd;
    for (int a = 0; a < 3; ++a) {
      const Vec3 e = h * Vec3::Unit(a);
      fd.col(a) = (d.apply(p + e) - d.apply(p - e)) / (2.0 * h);
    }
    worst = std::max(worst, (fd - d.jacobian(p)).cwiseAbs().maxCoeff());
  });
  EXPECT_LT(worst, 1e-7);
}

TEST(Deformation, PhantomDefaultIsInvertibleOnThePhantomsBox) {
  const geometry::TriangleMesh phantom = geometry::make_phantom(geometry::PhantomParams{});
  Vec3 lo, hi;
  bounding_box(phantom, lo, hi);
  const Deformation d = Deformation::phantom_default();
  double det_min = 1e9, det_max = 0.0, non_rigid = 0.0;
  on_grid(lo, hi, 25, [&](const Vec3& p) {
    const Mat3 J = d.jacobian(p);
    det_min = std::min(det_min, J.determinant());
    det_max = std::max(det_max, J.determinant());
    // R^T J - I: the strain-like part a rigid motion does not have.
    non_rigid = std::max(non_rigid, (d.rotation().transpose() * J - Mat3::Identity()).norm());
  });
  ::testing::Test::RecordProperty("det_J_min", std::to_string(det_min));
  ::testing::Test::RecordProperty("det_J_max", std::to_string(det_max));
  EXPECT_GT(det_min, 0.5);
  EXPECT_LT(det_max, 1.5);
  EXPECT_GT(non_rigid, 0.05) << "the preset must deform, not only move";
  // A rotation stays one.
  const Mat3 R = d.rotation();
  EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
}

TEST(Deformation, PhantomDefaultMovesThePhantomAFewMillimetres) {
  const geometry::TriangleMesh phantom = geometry::make_phantom(geometry::PhantomParams{});
  const Deformation d = Deformation::phantom_default();
  double max_move = 0.0, min_move = 1.0;
  for (const Vec3& v : phantom.vertices) {
    const double m = (d.apply(v) - v).norm();
    max_move = std::max(max_move, m);
    min_move = std::min(min_move, m);
  }
  ::testing::Test::RecordProperty("max_displacement_mm", std::to_string(max_move * 1e3));
  ::testing::Test::RecordProperty("min_displacement_mm", std::to_string(min_move * 1e3));
  // As the paper's deformed silicone phantom: millimetres, not centimetres,
  // and everywhere (a registration must find every vertex moved).
  EXPECT_GT(max_move, 0.003);
  EXPECT_LT(max_move, 0.005);
  EXPECT_GT(min_move, 0.0005);
}

}  // namespace
}  // namespace vfix::sim
