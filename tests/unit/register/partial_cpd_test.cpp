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
#include "partial_case.hpp"

namespace vfix::reg {
namespace {


using test_case::in_region_rms;
using test_case::PartialCase;

// registration_test.cpp's case, at full size under the sanitizers too.
PartialCase make_case(double bump) { return test_case::make_case(bump, 4); }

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
