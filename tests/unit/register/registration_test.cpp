// register_sets, the one entry of every registration method: names, the
// transform's form T = g + b (L - g), and the plain CPD path unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "core/register_method.hpp"
#include "geometry/organ_generators.hpp"
#include "register/registration.hpp"
#include "../concurrency/sanitizer_build.hpp"

namespace vfix::reg {
namespace {

constexpr double kDeg = M_PI / 180;

struct PartialCase {
  geometry::TriangleMesh organ;
  Points moving;              // the a-priori vertices
  Points truth;               // where each vertex really is
  RegisterInput input;
};

// A kidney (level 4; 3 under a sanitizer), its top 40 % (by height along
// `view`) scanned with 0.2 mm noise after a known rigid motion (12 deg,
// 8 mm) and a 2 mm bump.
PartialCase make_case(double bump) {
  PartialCase c;
  c.organ = geometry::make_organ(geometry::OrganShape::kidney, {test::kSanitized ? 3 : 4, 1.0});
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

TEST(RegisterMethods, EveryNameParsesBackAndTheOldCliNamesMapOn) {
  for (const RegisterMethodInfo& m : register_methods()) {
    ASSERT_EQ(parse_register_method(m.name), m.method) << m.name;
    EXPECT_STREQ(name(m.method), m.name);
  }
  EXPECT_EQ(parse_register_method("nonrigid"), RegisterMethod::cpd);
  EXPECT_EQ(parse_register_method("non-rigid"), RegisterMethod::cpd);
  EXPECT_EQ(parse_register_method("affine"), RegisterMethod::cpd_affine);
  EXPECT_EQ(parse_register_method("partial-cpd"), RegisterMethod::partial_cpd);
  EXPECT_FALSE(parse_register_method("surfce"));
  EXPECT_FALSE(parse_register_method(""));
  EXPECT_FALSE(info(RegisterMethod::cpd).overlap_aware);
  EXPECT_TRUE(info(kDefaultLiveMethod).live);
}

TEST(RegisterSets, RigidRecoversTheMotionFromAPartialScan) {
  const PartialCase c = make_case(0);
  RegisterOptions o;
  o.method = RegisterMethod::rigid;
  o.start.max_seconds = 0;  // budget by evaluations: a loaded machine must not change the answer
  const RegisterOutcome r = register_sets(c.input, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.start.status, StartStatus::converged) << r.start.detail;
  const double all = std::sqrt((r.moved - c.truth).rowwise().squaredNorm().mean());
  EXPECT_LT(all, 0.001) << "vertex RMS against the truth, whole organ";
  EXPECT_TRUE(r.quality.trustworthy) << quality_line(r.quality);
  EXPECT_STREQ(r.transform.local_kind(), "none");
}

TEST(RegisterSets, SurfaceFitsTheRegionAndFarFromTheDataOnlyTheGlobalPartActs) {
  const PartialCase c = make_case(0.002);
  RegisterOptions o;
  o.method = RegisterMethod::surface;
  o.start.max_seconds = 0;
  // Radii for a 120 mm organ (the defaults, 10 and 40 mm, leave little of it far from the data).
  o.support.blend_inner = 0.005;
  o.support.blend_outer = 0.020;
  const RegisterOutcome r = register_sets(c.input, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(in_region_rms(c, r.moved), 0.001);
  ASSERT_TRUE(r.transform.blend().active());
  int far = 0;
  for (Eigen::Index i = 0; i < c.moving.rows(); ++i) {
    const Vec3 y = c.moving.row(i).transpose();
    const Vec3 g = r.transform.global(y);
    if (r.transform.blend().distance(g) < r.transform.blend().outer()) continue;
    ++far;
    const Vec3 moved = r.moved.row(i).transpose();
    ASSERT_EQ(moved, g) << "vertex " << i << " beyond the blend moved by the local field";
  }
  EXPECT_GT(far, 100) << "the case has no vertex far from the data: it tests nothing";
  EXPECT_TRUE(r.quality.trustworthy) << quality_line(r.quality);
}

TEST(RegisterSets, PlainCpdOnAPartialScanIsReportedUntrustworthy) {
  const PartialCase c = make_case(0.002);
  RegisterOptions o;
  o.method = RegisterMethod::cpd;
  o.start.max_seconds = 0;
  o.cpd.max_iterations = 60;
  const RegisterOutcome r = register_sets(c.input, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.quality.trustworthy) << quality_line(r.quality);
  bool named = false;
  for (const Finding& f : r.quality.findings) named |= f.code == "partial-overlap-unsupported";
  EXPECT_TRUE(named) << quality_line(r.quality);
}

TEST(RegisterSets, TheCpdPathWithoutAStartIsCpdRegisterItself) {
  const PartialCase c = make_case(0);
  RegisterOptions o;
  o.method = RegisterMethod::cpd_rigid;
  o.rigid_start = false;
  o.cpd.max_iterations = 40;
  const RegisterOutcome r = register_sets(c.input, o);
  ASSERT_TRUE(r.ok) << r.error;
  CpdOptions co = o.cpd;
  co.method = CpdMethod::rigid;
  const CpdResult ref = cpd_register(c.input.fixed, c.input.moving, co);
  EXPECT_EQ(r.start.status, StartStatus::not_run);
  EXPECT_LT((r.moved - ref.moved).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RegisterSets, BadInputIsAnErrorNamingIt) {
  PartialCase c = make_case(0);
  RegisterInput cloud = c.input;
  cloud.triangles.clear();
  RegisterOptions o;
  o.method = RegisterMethod::surface;
  RegisterOutcome r = register_sets(cloud, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("needs the moving set as a surface"), std::string::npos) << r.error;
  RegisterInput nan = c.input;
  nan.fixed(3, 1) = NAN;
  r = register_sets(nan, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("fixed set has a non-finite"), std::string::npos) << r.error;
  RegisterInput few = c.input;
  few.fixed.conservativeResize(4, 3);
  r = register_sets(few, o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("at least 6"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace vfix::reg
