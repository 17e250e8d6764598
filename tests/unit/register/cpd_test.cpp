// Coherent point drift end to end: known rigid, affine and non-rigid
// (the phantom's deformation) registrations recovered, the transform moving
// points that were not registered, outliers, the approximations against the
// exact method, and the inputs it refuses.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cpd_test_data.hpp"
#include "geometry/phantom_generator.hpp"
#include "register/cpd.hpp"

namespace vfix::reg {
namespace {

using testdata::rms;

Points transformed(const Points& p, const Mat3& a, const Vec3& t) {
  return (p * a.transpose()).rowwise() + t.transpose();
}

double rotation_angle_between(const Mat3& a, const Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

const Mat3 kRotation = Eigen::AngleAxisd(0.5, Vec3(1, 2, 3).normalized()).toRotationMatrix();
const Vec3 kShift(0.005, -0.003, 0.002);  // m

TEST(CpdRigid, RecoversRotationScaleAndTranslation) {
  const Points y = testdata::sample_phantom(300, 1);
  const double s = 1.1;
  const Points x = transformed(y, s * kRotation, kShift);
  CpdOptions o;
  o.method = CpdMethod::rigid;
  const CpdResult r = cpd_register(x, y, o);
  ASSERT_EQ(r.transform.kind(), CpdTransform::Kind::rigid);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(rotation_angle_between(r.transform.rotation(), kRotation), 1e-7);
  EXPECT_NEAR(r.transform.scale(), s, 1e-8);
  EXPECT_LT((r.transform.translation() - kShift).norm(), 1e-8);
  EXPECT_LT(rms(r.moved, x), 1e-8);
}

TEST(CpdRigid, WithoutScaleKeepsItAtOne) {
  const Points y = testdata::sample_phantom(300, 2);
  const Points x = transformed(y, kRotation, kShift);
  CpdOptions o;
  o.method = CpdMethod::rigid;
  o.scale = false;
  const CpdResult r = cpd_register(x, y, o);
  EXPECT_DOUBLE_EQ(r.transform.scale(), 1.0);
  EXPECT_LT(rotation_angle_between(r.transform.rotation(), kRotation), 1e-7);
  EXPECT_LT(rms(r.moved, x), 1e-8);
}

TEST(CpdAffine, RecoversAShear) {
  const Points y = testdata::sample_phantom(300, 3);
  Mat3 b;
  b << 1.05, 0.10, 0.00,
      -0.05, 0.95, 0.08,
       0.02, 0.00, 1.10;
  const Points x = transformed(y, b, kShift);
  CpdOptions o;
  o.method = CpdMethod::affine;
  const CpdResult r = cpd_register(x, y, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LT((r.transform.linear() - b).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((r.transform.translation() - kShift).norm(), 1e-8);
}

// The transform, applied to points that were not registered (the phantom's
// target curve), moves them as the truth does.
TEST(CpdRigid, TransformMovesOtherPoints) {
  const Points y = testdata::sample_phantom(300, 4);
  const Points x = transformed(y, 0.9 * kRotation, kShift);
  CpdOptions o;
  o.method = CpdMethod::rigid;
  const CpdResult r = cpd_register(x, y, o);
  const auto curve = geometry::make_phantom_curve(geometry::PhantomParams{});
  Points c(static_cast<Eigen::Index>(curve.size()), 3);
  for (size_t i = 0; i < curve.size(); ++i) c.row(static_cast<Eigen::Index>(i)) = curve[i].transpose();
  EXPECT_LT(rms(r.transform.apply(c), transformed(c, 0.9 * kRotation, kShift)), 1e-8);
}

// Outliers spread over the phantom's box: with w = 0.3 the rigid fit stays
// on the inliers; with w = 0 they pull it off.
TEST(CpdRigid, OutlierWeightResistsClutter) {
  const Points y = testdata::sample_phantom(300, 5);
  const Points inliers = testdata::add_noise(transformed(y, kRotation, kShift), 0.0002, 6);
  std::mt19937_64 g(7);
  Points x(400, 3);
  x.topRows(300) = inliers;
  for (Eigen::Index i = 300; i < 400; ++i)
    x.row(i) = Eigen::RowVector3d(0.1 * testdata::uniform(g) - 0.02, 0.1 * testdata::uniform(g) - 0.02,
                                  0.05 * testdata::uniform(g));
  CpdOptions o;
  o.method = CpdMethod::rigid;
  o.w = 0.3;
  const CpdResult robust = cpd_register(x, y, o);
  o.w = 0.0;
  const CpdResult plain = cpd_register(x, y, o);
  const double robust_err = rms(robust.moved, transformed(y, kRotation, kShift));
  const double plain_err = rms(plain.moved, transformed(y, kRotation, kShift));
  EXPECT_LT(robust_err, 0.0003);
  EXPECT_GT(plain_err, 2 * robust_err);
}

// The phantom's known deformation (a few mm) of surface samples: X is the
// deformed moving set itself, shuffled, with 0.05 mm noise (a correspondence
// exists), or a different sampling of the deformed surface (none does: the
// error then is bounded by the sampling's spacing, ~6 mm at 300 points).
struct Deformed {
  Points y, x, truth;
};
Deformed deformed_phantom(Eigen::Index m, Eigen::Index n, bool same_samples = true) {
  Deformed d;
  d.y = testdata::sample_phantom(m, 11);
  d.truth = testdata::deform(d.y);
  if (same_samples) {
    Points src = testdata::deform(testdata::sample_phantom(n, 11));  // m <= n: a superset of y
    std::mt19937_64 g(14);
    for (Eigen::Index i = n - 1; i > 0; --i)
      src.row(i).swap(src.row(static_cast<Eigen::Index>(g() % static_cast<uint64_t>(i + 1))));
    d.x = testdata::add_noise(src, 0.00005, 13);
  } else {
    d.x = testdata::add_noise(testdata::deform(testdata::sample_phantom(n, 12)), 0.00005, 13);
  }
  return d;
}

// Myronenko's default kernel, stiffer: the phantom is a thin slab whose top
// and bottom share a footprint, and a soft field (lambda 2) can fold one onto
// the other from a different sampling (a z-mirror, measured).
CpdOptions nonrigid_options() {
  CpdOptions o;
  o.method = CpdMethod::nonrigid;
  o.beta = 2.0;
  o.lambda = 10.0;
  return o;
}

Points rows_of(const std::vector<Vec3>& v) {
  Points p(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return p;
}

TEST(CpdNonrigid, RecoversThePhantomDeformation) {
  const Deformed d = deformed_phantom(300, 360);
  const double before = rms(d.y, d.truth);
  const CpdResult r = cpd_register(d.x, d.y, nonrigid_options());
  const double after = rms(r.moved, d.truth);
  EXPECT_GT(before, 0.0015);
  EXPECT_LT(after, 0.0005) << "before " << before;  // measured 0.31 mm: beta 2 is wider than the bumps
  EXPECT_GT(r.iterations, 1);
  EXPECT_TRUE(r.converged);
  // The transform reproduces the moved set, and moves other points (the
  // phantom mesh's vertices, the target curve) as the deformation does.
  EXPECT_LT(rms(r.transform.apply(d.y), r.moved), 1e-9);
  for (const Points& other :
       {rows_of(testdata::phantom_mesh().vertices), rows_of(geometry::make_phantom_curve(geometry::PhantomParams{}))}) {
    const Points truth = testdata::deform(other);
    EXPECT_LT(rms(r.transform.apply(other), truth), 0.3 * rms(other, truth));
  }
}

TEST(CpdNonrigid, ReducesTheErrorFromAnotherSampling) {
  const Deformed d = deformed_phantom(300, 300, false);
  CpdOptions o = nonrigid_options();
  o.beta = 3.0;
  o.lambda = 50.0;
  const CpdResult r = cpd_register(d.x, d.y, o);
  EXPECT_LT(rms(r.moved, d.truth), 0.6 * rms(d.y, d.truth));
}

// Approximations against the exact method on the same problem.
TEST(CpdNonrigid, TruncatedEStepMatchesDirect) {
  const Deformed d = deformed_phantom(300, 350, false);
  CpdOptions o = nonrigid_options();
  o.e_step = EStep::direct;
  const CpdResult direct = cpd_register(d.x, d.y, o);
  o.e_step = EStep::truncated;
  const CpdResult truncated = cpd_register(d.x, d.y, o);
  EXPECT_EQ(truncated.e_step_used, "truncated x" + std::to_string(truncated.iterations));
  EXPECT_LT(rms(direct.moved, truncated.moved), 1e-7);  // m
  EXPECT_EQ(direct.iterations, truncated.iterations);
}

TEST(CpdNonrigid, BinnedThenTruncatedMatchesDirect) {
  const Deformed d = deformed_phantom(300, 350, false);
  CpdOptions o = nonrigid_options();
  o.e_step = EStep::direct;
  const CpdResult direct = cpd_register(d.x, d.y, o);
  o.e_step = EStep::automatic;
  const CpdResult fast = cpd_register(d.x, d.y, o);
  EXPECT_NE(fast.e_step_used.find("truncated"), std::string::npos) << fast.e_step_used;
  EXPECT_LT(rms(direct.moved, fast.moved), 0.02 * rms(direct.moved, d.truth)) << fast.e_step_used;
}

TEST(CpdNonrigid, NystromMStepMatchesExact) {
  const Deformed d = deformed_phantom(300, 300);
  CpdOptions o = nonrigid_options();
  o.low_rank = LowRank::exact;
  const CpdResult exact = cpd_register(d.x, d.y, o);
  o.low_rank = LowRank::nystrom;
  o.rank = 150;
  const CpdResult nystrom = cpd_register(d.x, d.y, o);
  EXPECT_EQ(exact.m_step_used, "exact");
  EXPECT_EQ(nystrom.m_step_used.rfind("nystrom k=150", 0), 0u) << nystrom.m_step_used;
  const double truth_exact = rms(exact.moved, d.truth);
  const double truth_nystrom = rms(nystrom.moved, d.truth);
  EXPECT_LT(rms(exact.moved, nystrom.moved), 0.05 * truth_exact);
  EXPECT_LT(truth_nystrom, 1.05 * truth_exact);
  EXPECT_LT(nystrom.transform.centre_count(), exact.transform.centre_count());
}

TEST(CpdNonrigid, ThreadCountDoesNotChangeTheResult) {
  const Deformed d = deformed_phantom(200, 200);
  CpdOptions o = nonrigid_options();
  o.threads = 1;
  const CpdResult one = cpd_register(d.x, d.y, o);
  o.threads = 2;
  const CpdResult two = cpd_register(d.x, d.y, o);
  EXPECT_LT(rms(one.moved, two.moved), 1e-12);
}

TEST(Cpd, ReportsProgressAndCanBeCancelled) {
  const Deformed d = deformed_phantom(150, 150);
  CpdOptions o = nonrigid_options();
  std::vector<double> sigma2;
  o.on_iteration = [&](const CpdProgress& p) { sigma2.push_back(p.sigma2); };
  const CpdResult r = cpd_register(d.x, d.y, o);
  ASSERT_EQ(static_cast<int>(sigma2.size()), r.iterations);
  EXPECT_LT(sigma2.back(), 0.1 * sigma2.front());
  std::atomic<bool> cancel{true};
  o.cancel = &cancel;
  o.normalisation = Normalisation::none;
  const CpdResult c = cpd_register(d.x, d.y, o);
  EXPECT_TRUE(c.cancelled);
  EXPECT_FALSE(c.converged);
  EXPECT_EQ(c.iterations, 0);
  EXPECT_EQ(rms(c.moved, d.y), 0.0);  // nothing moved yet
}

void expect_rejected(const Points& x, const Points& y, const CpdOptions& o, const std::string& words) {
  try {
    cpd_register(x, y, o);
    ADD_FAILURE() << "accepted; expected a message with '" << words << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(Cpd, RejectsBadInputNamingTheProblem) {
  const Points y = testdata::sample_phantom(50, 21);
  const Points x = testdata::sample_phantom(60, 22);
  const CpdOptions o;
  expect_rejected(Points(0, 3), y, o, "fixed set X is empty");
  expect_rejected(x, Points(0, 3), o, "moving set Y is empty");
  Points bad = y;
  bad(7, 1) = std::nan("");
  expect_rejected(x, bad, o, "moving set Y has a non-finite coordinate at row 7");
  bad = x;
  bad(3, 2) = std::numeric_limits<double>::infinity();
  expect_rejected(bad, y, o, "fixed set X has a non-finite coordinate at row 3");
  expect_rejected(Points::Constant(10, 3, 0.01), y, o, "fixed set X has all its points at one place");
  auto with = [&](auto edit) {
    CpdOptions c;
    edit(c);
    return c;
  };
  expect_rejected(x, y, with([](CpdOptions& c) { c.w = 1.0; }), "w (outlier weight)");
  expect_rejected(x, y, with([](CpdOptions& c) { c.w = -0.1; }), "w (outlier weight)");
  expect_rejected(x, y, with([](CpdOptions& c) { c.beta = 0; }), "beta");
  expect_rejected(x, y, with([](CpdOptions& c) { c.lambda = -1; }), "lambda");
  expect_rejected(x, y, with([](CpdOptions& c) { c.max_iterations = 0; }), "max_iterations");
  expect_rejected(x, y, with([](CpdOptions& c) { c.tolerance = std::numeric_limits<double>::quiet_NaN(); }), "tolerance");
  expect_rejected(x, y, with([](CpdOptions& c) { c.threads = 0; }), "threads");
  expect_rejected(x, y, with([](CpdOptions& c) { c.cutoff = 0; }), "cutoff");
  expect_rejected(x, y, with([](CpdOptions& c) { c.rank = -2; }), "rank");
}

}  // namespace
}  // namespace vfix::reg
