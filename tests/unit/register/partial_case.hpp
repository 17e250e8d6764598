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

// The kidney seen along a view: its vertices as rows, each one's height
// along the view about the centroid, sorted, and the height above which the
// top 40 % lies (what the cases scan). `level`: the icosphere level (4:
// 2 562 vertices).
struct ViewedKidney {
  geometry::TriangleMesh organ;
  Points moving;
  Vec3 view = Vec3(0.3, 0.2, 1).normalized();
  Vec3 centre = Vec3::Zero();
  std::vector<double> h, sorted;
  double cut = 0;
};

inline ViewedKidney viewed_kidney(int level) {
  ViewedKidney k;
  k.organ = geometry::make_organ(geometry::OrganShape::kidney, {level, 1.0});
  const auto n = static_cast<Eigen::Index>(k.organ.vertices.size());
  k.moving.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) k.moving.row(i) = k.organ.vertices[static_cast<size_t>(i)].transpose();
  k.centre = k.moving.colwise().mean().transpose();
  k.h.resize(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) k.h[static_cast<size_t>(i)] = (k.moving.row(i).transpose() - k.centre).dot(k.view);
  k.sorted = k.h;
  std::sort(k.sorted.begin(), k.sorted.end());
  k.cut = k.sorted[static_cast<size_t>(0.6 * static_cast<double>(n))];
  return k;
}

inline PartialCase make_case(double bump, int level) {
  constexpr double kDeg = M_PI / 180;
  PartialCase c;
  const ViewedKidney kid = viewed_kidney(level);
  c.organ = kid.organ;
  c.moving = kid.moving;
  const auto n = static_cast<Eigen::Index>(c.organ.vertices.size());
  const Vec3& view = kid.view;
  const Vec3& centre = kid.centre;
  const std::vector<double>& h = kid.h;
  const double cut = kid.cut;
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
