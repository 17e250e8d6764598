// register_sets, the one entry of every registration method: names, the
// transform's form T = g + b (L - g), and the plain CPD path unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "core/register_method.hpp"
#include "geometry/organ_generators.hpp"
#include "register/registration.hpp"
#include "partial_case.hpp"
#include "../concurrency/sanitizer_build.hpp"

namespace vfix::reg {
namespace {


using test_case::in_region_rms;
using test_case::PartialCase;

// Level 3 under a sanitizer (each registration ~10x slower).
PartialCase make_case(double bump) { return test_case::make_case(bump, test::kSanitized ? 3 : 4); }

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

// A bend of the scanned patch, as the benchmark's `bend` family: the kidney's
// upper half (120 mm long) sags along the view by up to `depth` x ((x - x0) /
// 60 mm)^2, x along its long axis, x0 off the patch's middle, so the patch
// both shifts and tilts;
// its top 40 % is scanned (the vertices, 0.2 mm noise). Then a rigid motion
// (angle about a fixed axis, offset) about the patch's centroid: the truth.
// A rigid fit to the patch alone reads the bend as a tilt and a slide.
struct BendCase {
  PartialCase c;
  std::vector<bool> scanned;
};

BendCase bend_case(double depth, double angle, const Vec3& offset) {
  BendCase b;
  PartialCase& c = b.c;
  const test_case::ViewedKidney kid = test_case::viewed_kidney(test::kSanitized ? 3 : 4);
  c.organ = kid.organ;
  c.moving = kid.moving;
  const auto n = static_cast<Eigen::Index>(c.organ.vertices.size());
  const Vec3& view = kid.view;
  const Vec3& centre = kid.centre;
  const std::vector<double>& h = kid.h;
  const std::vector<double>& sorted = kid.sorted;
  const double cut = kid.cut;
  const double median = sorted[static_cast<size_t>(n / 2)];
  b.scanned.assign(static_cast<size_t>(n), false);
  Vec3 patch = Vec3::Zero();
  int count = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (h[static_cast<size_t>(i)] >= cut) b.scanned[static_cast<size_t>(i)] = true, patch += c.moving.row(i).transpose(), ++count;
  patch /= count;
  const Mat3 R = Eigen::AngleAxisd(angle, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  c.truth.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 y = c.moving.row(i).transpose();
    const double u = (y.x() - centre.x() - 0.02) / 0.06;
    // Only the upper half bends (weight 0 below the median height, 1 at the
    // top): the unscanned side stays where the a-priori model has it.
    const double w = std::clamp((h[static_cast<size_t>(i)] - median) / (sorted.back() - median), 0.0, 1.0);
    const Vec3 bent = y - depth * u * u * w * view;
    c.truth.row(i) = (R * (bent - patch) + patch + offset).transpose();
  }
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.0002);
  c.input.fixed.resize(count, 3);
  for (Eigen::Index i = 0, k = 0; i < n; ++i)
    if (b.scanned[static_cast<size_t>(i)])
      c.input.fixed.row(k++) = c.truth.row(i) + Eigen::RowVector3d(noise(rng), noise(rng), noise(rng));
  c.input.moving = c.moving;
  c.input.triangles = c.organ.triangles;
  return b;
}

bool has_finding(const QualityReport& q, const char* code) {
  for (const Finding& f : q.findings)
    if (f.code == code) return true;
  return false;
}

// RMS of |T(y) - truth| over the vertices farther than 10 mm from the data.
double outside_rms(const PartialCase& c, const Points& moved) {
  double sum = 0;
  int count = 0;
  for (Eigen::Index i = 0; i < moved.rows(); ++i) {
    const double d = (c.input.fixed.rowwise() - c.truth.row(i)).rowwise().norm().minCoeff();
    if (d <= 0.010) continue;
    sum += (moved.row(i) - c.truth.row(i)).squaredNorm();
    ++count;
  }
  return std::sqrt(sum / std::max(count, 1));
}

// The lever arm (issue 20's last blind spot): the rigid start fits the bent
// patch with a tilt and a slide that carry the unscanned side millimetres
// off. The data do not clearly prefer that pose over the a-priori one, so
// `rigid` keeps the a-priori pose, and when made to take the start's, its
// report refuses it (placement-unjustified).
TEST(RegisterSets, ARigidSlideOnABentPatchIsNotTrusted) {
  const BendCase b = bend_case(0.008, 0, Vec3::Zero());
  RegisterOptions o;
  o.method = RegisterMethod::rigid;
  o.start.max_seconds = 0;
  const RegisterOutcome r = register_sets(b.c.input, o);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("%s\n%s\nstart %.2f deg, %.2f mm; outside: a priori %.2f mm, result %.2f mm\n", r.detail.c_str(),
              quality_line(r.quality).c_str(), r.start.angle * 180 / M_PI, r.start.t.norm() * 1e3,
              outside_rms(b.c, b.c.moving) * 1e3, outside_rms(b.c, r.moved) * 1e3);
  // The start did slide: what a rigid fit of this patch gives.
  Points slid(b.c.moving.rows(), 3);
  for (Eigen::Index i = 0; i < slid.rows(); ++i) slid.row(i) = r.start.apply(Vec3(b.c.moving.row(i).transpose())).transpose();
  ASSERT_GT(outside_rms(b.c, slid), outside_rms(b.c, b.c.moving) + 0.001) << "the start did not slide: this tests nothing";
  // By default the a-priori pose is kept (the data prefer the start by
  // less than rigid_prior_preference), exactly, and the start is reported
  // as the alternative.
  EXPECT_TRUE(r.apriori_kept) << r.detail;
  EXPECT_EQ(r.moved, b.c.moving);
  EXPECT_DOUBLE_EQ(r.placement_cost_ratio, 1.0);
  EXPECT_GT(r.alternative_difference, 0.001) << "the start's pose lies mm away near the data";
  EXPECT_FALSE(has_finding(r.quality, "placement-unjustified")) << quality_line(r.quality);

  // The start's pose forced: the report refuses it, naming why.
  o.rigid_prior_preference = 0;
  const RegisterOutcome slide = register_sets(b.c.input, o);
  ASSERT_TRUE(slide.ok) << slide.error;
  std::printf("%s\n", quality_line(slide.quality).c_str());
  EXPECT_FALSE(slide.apriori_kept);
  EXPECT_GT(slide.placement_cost_ratio, 1);
  EXPECT_LT(slide.placement_cost_ratio, o.quality.placement_ratio);
  EXPECT_GT(slide.quality.placement_nodata_max, o.quality.placement_motion);
  EXPECT_FALSE(slide.quality.trustworthy) << quality_line(slide.quality);
  EXPECT_TRUE(has_finding(slide.quality, "placement-unjustified")) << quality_line(slide.quality);
}

// The same organ really misplaced (25 deg, 20 mm) and bent a little: the
// data prefer the start by far, and it is kept and trusted.
TEST(RegisterSets, ARealMisplacementIsKeptAndTrusted) {
  const BendCase b = bend_case(0.001, 25 * M_PI / 180, Vec3(0.012, -0.012, 0.010));
  RegisterOptions o;
  o.method = RegisterMethod::rigid;
  o.start.max_seconds = 0;
  const RegisterOutcome r = register_sets(b.c.input, o);
  ASSERT_TRUE(r.ok) << r.error;
  std::printf("%s\n%s\n", r.detail.c_str(), quality_line(r.quality).c_str());
  EXPECT_EQ(r.start.status, StartStatus::converged) << r.start.detail;
  EXPECT_FALSE(r.apriori_kept);
  EXPECT_GT(r.placement_cost_ratio, 4 * o.quality.placement_ratio);
  EXPECT_FALSE(has_finding(r.quality, "placement-unjustified")) << quality_line(r.quality);
  EXPECT_TRUE(r.quality.trustworthy) << quality_line(r.quality);
  EXPECT_LT(outside_rms(b.c, r.moved), 0.002) << "mm-scale: the start's slide of the small bend remains";
  EXPECT_LT(in_region_rms(b.c, r.moved), 0.002);
}

// nicp and partial_cpd on the bend: both fit from the start's pose and from
// the a-priori pose (register_sets), and keep the a-priori one, with the
// other reported as the alternative.
TEST(RegisterSets, TheFitsKeepTheAprioriPoseOnABendTheStartSlidesOn) {
  const BendCase b = bend_case(0.008, 0, Vec3::Zero());
  for (const RegisterMethod m : {RegisterMethod::nicp, RegisterMethod::partial_cpd}) {
    RegisterOptions o;
    o.method = m;
    o.start.max_seconds = 0;
    const RegisterOutcome r = register_sets(b.c.input, o);
    ASSERT_TRUE(r.ok) << name(m) << ": " << r.error;
    std::printf("%s: %s\n%s\n", name(m), r.detail.c_str(), quality_line(r.quality).c_str());
    EXPECT_GT(r.start.angle * 180 / M_PI + r.start.t.norm() * 1e3, 1.0) << name(m) << ": the start did not move";
    EXPECT_TRUE(r.apriori_kept) << name(m) << ": " << r.detail;
    EXPECT_LT((r.transform.rotation() - Mat3::Identity()).norm(), 1e-12) << name(m);
    EXPECT_LT(r.transform.translation().norm(), 1e-12) << name(m);
    EXPECT_DOUBLE_EQ(r.placement_cost_ratio, 1.0) << name(m);
    EXPECT_GT(r.alternative_cost_ratio, 0) << name(m) << ": no alternative reported";
    EXPECT_GT(r.alternative_difference, 0) << name(m);
    if (m == RegisterMethod::nicp) {
      // Its compact field leaves the unscanned side where the a-priori
      // model has it.
      EXPECT_LT(outside_rms(b.c, r.moved), outside_rms(b.c, b.c.moving) + 0.0001) << name(m);
      EXPECT_TRUE(r.quality.trustworthy) << name(m) << ": " << quality_line(r.quality);
    }
    // (partial_cpd's Gaussian field, beta 60 mm, carries ~0.5 mm of the bend
    // beyond the data, and its report says so: moved-without-data.)
  }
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
