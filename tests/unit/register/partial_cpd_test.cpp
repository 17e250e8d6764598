// The partial_cpd method through register_sets: on a partial scan of a
// kidney (the top 40 %, after a rigid motion and a 2 mm bump) the scanned
// region lands on the truth, and far from the data only the global part acts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "../concurrency/sanitizer_build.hpp"
#include "geometry/organ_generators.hpp"
#include "register/partial_cpd.hpp"
#include "register/registration.hpp"

namespace vfix::reg {
namespace {

constexpr double kDeg = M_PI / 180;

struct PartialCase {
  Points moving;  // the a-priori vertices
  Points truth;   // where each vertex really is
  RegisterInput input;
};

// As registration_test.cpp's case: a kidney, its top 40 % along `view`
// scanned (the deformed vertices, 0.2 mm noise) after 12 deg, 8 mm and a
// 2 mm Gaussian bump (20 mm wide) at the top.
PartialCase make_case(double bump) {
  PartialCase c;
  const geometry::TriangleMesh organ = geometry::make_organ(geometry::OrganShape::kidney, {4, 1.0});
  const auto n = static_cast<Eigen::Index>(organ.vertices.size());
  c.moving.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) c.moving.row(i) = organ.vertices[static_cast<size_t>(i)].transpose();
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
  c.input.triangles = organ.triangles;
  return c;
}

// RMS over the vertices within 10 mm of the data of |T(y) - truth|.
double in_region_rms(const PartialCase& c, const Points& moved) {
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

TEST(PartialCpd, FitsTheRegionAndFarFromTheDataOnlyTheGlobalPartActs) {
  const PartialCase c = make_case(0.002);
  RegisterOptions o;
  o.method = RegisterMethod::partial_cpd;
  o.start.max_seconds = 0;  // budget by evaluations: a loaded machine must not change the answer
  // Radii for a 120 mm organ (the defaults leave little of it far from the data).
  o.support.blend_inner = 0.005;
  o.support.blend_outer = 0.020;
  auto po = std::make_shared<PartialCpdOptions>();
  o.partial = po;
  const RegisterOutcome r = register_sets(c.input, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_STREQ(r.transform.local_kind(), "cpd");
  ASSERT_TRUE(r.cpd.has_value());
  EXPECT_LE(r.moving_used, static_cast<std::size_t>(po->max_points));
  const double rms = in_region_rms(c, r.moved);
  EXPECT_LE(rms, 0.001) << r.detail;
  // The same case with the rigid start alone is worse: the field did work.
  RegisterOptions rigid = o;
  rigid.method = RegisterMethod::rigid;
  const RegisterOutcome rr = register_sets(c.input, rigid);
  ASSERT_TRUE(rr.ok) << rr.error;
  EXPECT_LT(rms, in_region_rms(c, rr.moved));
  ASSERT_TRUE(r.transform.blend().active());
  int far = 0;
  for (Eigen::Index i = 0; i < c.moving.rows(); ++i) {
    const Vec3 g = r.transform.global(c.moving.row(i).transpose());
    if (r.transform.blend().distance(g) < r.transform.blend().outer()) continue;
    ++far;
    ASSERT_EQ(Vec3(r.moved.row(i).transpose()), g) << "vertex " << i << " beyond the blend moved by the local field";
  }
  EXPECT_GT(far, 100) << "the case has no vertex far from the data: it tests nothing";
}

TEST(PartialCpd, OptionsOutOfRangeAreAnErrorNamingThem) {
  const PartialCase c = make_case(0);
  RegisterOptions o;
  o.method = RegisterMethod::partial_cpd;
  o.start.max_seconds = 0;
  auto po = std::make_shared<PartialCpdOptions>();
  po->kappa = 0;
  o.partial = po;
  const RegisterOutcome r = register_sets(c.input, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("kappa"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace vfix::reg
