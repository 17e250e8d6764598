// The partial-scan case the register_sets tests share: a kidney, its top
// 40 % (by height along a view) scanned with 0.2 mm noise after a known rigid
// motion (12 deg, 8 mm) and a Gaussian bump (20 mm wide) at the top; and the
// in-region error against the truth.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/organ_generators.hpp"
#include "register/registration.hpp"

namespace vfix::reg::test_case {

struct PartialCase {
  geometry::TriangleMesh organ;
  Points moving;              // the a-priori vertices
  Points truth;               // where each vertex really is
  RegisterInput input;
};

// `level`: the icosphere level of the kidney (4: 2 562 vertices).
inline PartialCase make_case(double bump, int level) {
  constexpr double kDeg = M_PI / 180;
  PartialCase c;
  c.organ = geometry::make_organ(geometry::OrganShape::kidney, {level, 1.0});
  const auto n = static_cast<Eigen::Index>(c.organ.vertices.size());
  c.moving.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) c.moving.row(i) = c.organ.vertices[static_cast<size_t>(i)].transpose();
  const Vec3 view = Vec3(0.3, 0.2, 1).normalized();
  const Vec3 centre = c.moving.colwise().mean().transpose();
  std::vector<double> h(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) h[static_cast<size_t>(i)] = (c.moving.row(i).transpose() - centre).dot(view);
  std::vector<double> sorted = h;
  std::sort(sorted.begin(), sorted.end());
  const double cut = sorted[static_cast<size_t>(0.6 * static_cast<double>(n))];
  const Mat3 R = Eigen::AngleAxisd(12 * kDeg, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vec3 t(0.008, -0.003, 0.002);
  Vec3 top = centre;
  double best = -1;
  for (Eigen::Index i = 0; i < n; ++i)
    if (h[static_cast<size_t>(i)] > best) best = h[static_cast<size_t>(i)], top = c.moving.row(i).transpose();
  c.truth.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 y = c.moving.row(i).transpose();
    const Vec3 d = bump * std::exp(-(y - top).squaredNorm() / (2 * 0.02 * 0.02)) * view;
    c.truth.row(i) = (R * (y + d) + t).transpose();
  }
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 0.0002);
  std::vector<Eigen::Index> scanned;
  for (Eigen::Index i = 0; i < n; ++i)
    if (h[static_cast<size_t>(i)] >= cut) scanned.push_back(i);
  c.input.fixed.resize(static_cast<Eigen::Index>(scanned.size()), 3);
  for (size_t k = 0; k < scanned.size(); ++k)
    c.input.fixed.row(static_cast<Eigen::Index>(k)) =
        c.truth.row(scanned[k]) + Eigen::RowVector3d(noise(rng), noise(rng), noise(rng));
  c.input.moving = c.moving;
  c.input.triangles = c.organ.triangles;
  return c;
}

// RMS over the vertices within 10 mm of the data of |T(y) - truth|.
inline double in_region_rms(const PartialCase& c, const Points& moved) {
  double sum = 0;
  int count = 0;
  for (Eigen::Index i = 0; i < moved.rows(); ++i) {
    const double d = (c.input.fixed.rowwise() - c.truth.row(i)).rowwise().norm().minCoeff();
    if (d > 0.010) continue;
    sum += (moved.row(i) - c.truth.row(i)).squaredNorm();
    ++count;
  }
  return std::sqrt(sum / std::max(count, 1));
}

}  // namespace vfix::reg::test_case
