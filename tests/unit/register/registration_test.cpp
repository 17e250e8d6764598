// register_sets, the one entry of every registration method: names, the
// transform's form T = g + b (L - g), and the plain CPD path unchanged.
#include <gtest/gtest.h>

#include <cmath>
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
