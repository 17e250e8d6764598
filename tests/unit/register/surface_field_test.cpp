// The surface field at organ scale (register/surface_field.hpp): the
// compact kernel, the cap on the centres, and the sparse normal equations
// against the dense reference.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "geometry/organ_generators.hpp"
#include "register/registration.hpp"
#include "register/surface_field.hpp"
#include "../concurrency/sanitizer_build.hpp"

namespace vfix::reg {
namespace {

// An egg-crate height field z = h cos(x / a) cos(y / b) over |x|, |y| <=
// half, sampled on a square grid of `step`, with its upward normals (a
// surface whose shape pins down every rigid motion, unlike a sphere's). The
// contacts are each sample's true position: pushed along its normal by a
// Gaussian bump of `bump` (width 10 mm), then moved by a small rigid motion.
struct Patch {
  Points model, normals, contacts;
};

Patch make_patch(double h, double half, double step, double bump) {
  const double a = 0.025, b = 0.035;
  std::vector<Vec3> v, n;
  for (double x = -half; x <= half + 1e-12; x += step)
    for (double y = -half; y <= half + 1e-12; y += step) {
      v.emplace_back(x, y, h * std::cos(x / a) * std::cos(y / b));
      n.push_back(Vec3(h / a * std::sin(x / a) * std::cos(y / b), h / b * std::cos(x / a) * std::sin(y / b), 1)
                      .normalized());
    }
  const auto N = static_cast<Eigen::Index>(v.size());
  Patch p;
  p.model.resize(N, 3);
  p.normals.resize(N, 3);
  p.contacts.resize(N, 3);
  const Mat3 R = Eigen::AngleAxisd(0.01, Vec3(1, 2, 0).normalized()).toRotationMatrix();
  const Vec3 t(0.0004, -0.0003, 0.0002);
  const Vec3 top(0.005, -0.004, 0);
  for (Eigen::Index i = 0; i < N; ++i) {
    const Vec3 q = v[static_cast<size_t>(i)];
    const double r2 = (Vec3(q.x(), q.y(), 0) - top).squaredNorm();
    p.model.row(i) = q.transpose();
    p.normals.row(i) = n[static_cast<size_t>(i)].transpose();
    p.contacts.row(i) = (R * (q + bump * std::exp(-r2 / (2 * 0.01 * 0.01)) * n[static_cast<size_t>(i)]) + t).transpose();
  }
  return p;
}

// RMS over the model of |T(y) - where y really is|, and before (T = identity).
double vertex_rms(const SurfaceField& f, const Patch& p) {
  double sum = 0;
  for (Eigen::Index i = 0; i < p.model.rows(); ++i)
    sum += (f.apply(Vec3(p.model.row(i).transpose())) - Vec3(p.contacts.row(i).transpose())).squaredNorm();
  return std::sqrt(sum / static_cast<double>(p.model.rows()));
}
double before(const Patch& p) { return std::sqrt((p.model - p.contacts).rowwise().squaredNorm().mean()); }

TEST(SurfaceField, TheKernelIsCompactAndTheFieldExactlyZeroBeyondItsSupport) {
  EXPECT_EQ(wendland_c2(0), 1.0);
  EXPECT_EQ(wendland_c2(1), 0.0);
  EXPECT_EQ(wendland_c2(1.5), 0.0);
  EXPECT_NEAR(wendland_c2(1 - 1e-4), 0.0, 1e-15);  // (1 - x)^4: C^2 at the support
  // Its peak curves as the Gaussian of the stated width: psi(r / rho) ~ 1 - r^2 / (2 s^2).
  const double s = 0.005, rho = kWendlandSupportPerWidth * s, r = 1e-5;
  EXPECT_NEAR(wendland_c2(r / rho), 1 - r * r / (2 * s * s), 5e-9);  // 20 (r / rho)^3 = 1.8e-9

  Points c(2, 3), n(2, 3);
  c << 0, 0, 0, 0.01, 0, 0;
  n << 0, 0, 1, 0, 0, 1;
  Eigen::VectorXd a(2);
  a << 0.001, -0.002;
  const SurfaceField f(Mat3::Identity(), Vec3::Zero(), c, n, a, s);
  EXPECT_NEAR(f.displacement(Vec3::Zero()).z(), 0.001 - 0.002 * wendland_c2(0.01 / rho), 1e-15);
  for (double d : {rho + 1e-9, rho + 0.001, 0.1, 10.0}) {
    EXPECT_EQ(f.displacement(Vec3(0.01 + d, 0, 0)), Vec3::Zero()) << d;
    EXPECT_EQ(f.displacement(Vec3(0, -d, 0)), Vec3::Zero()) << d;
  }
}

TEST(SurfaceField, TheSparseSolveTakesTheDenseReferencesSteps) {
  // A 60 x 60 mm patch, 1.5 mm samples, a 1 mm bump: ~200 centres, small
  // enough for the dense reference.
  const Patch p = make_patch(0.008, 0.03, test::kSanitized ? 0.003 : 0.0015, 0.001);
  SurfaceFieldOptions o;
  SurfaceFieldOptions dense = o;
  dense.dense_reference = true;
  const SurfaceFieldResult a = fit_surface_field(p.model, p.normals, p.contacts, Mat3::Identity(), Vec3::Zero(), o);
  const SurfaceFieldResult b = fit_surface_field(p.model, p.normals, p.contacts, Mat3::Identity(), Vec3::Zero(), dense);
  ASSERT_GT(a.field.centres(), 50);
  EXPECT_EQ(a.field.centres(), b.field.centres());
  EXPECT_EQ(a.iterations, b.iterations);
  double worst = 0;
  for (Eigen::Index i = 0; i < p.model.rows(); ++i) {
    const Vec3 y = p.model.row(i).transpose();
    worst = std::max(worst, (a.field.apply(y) - b.field.apply(y)).norm());
  }
  EXPECT_LT(worst, 1e-9) << "sparse vs dense, m";
  std::printf("sparse vs dense: %.2e m apart; vertex RMS %.4f mm from %.4f mm\n", worst,
              vertex_rms(a.field, p) * 1e3, before(p) * 1e3);
  // And both fit the noise-free data.
  EXPECT_LT(a.rms, 5e-5);
  EXPECT_LT(a.cost, 1e-3 * a.cost_start);

  // With the rigid part held, R and t stay the start's, bit for bit, on both paths.
  const Mat3 R0 = Eigen::AngleAxisd(0.004, Vec3::UnitX()).toRotationMatrix();
  const Vec3 t0(0.0003, 0, 0);
  o.fit_rigid = false;
  dense.fit_rigid = false;
  const SurfaceFieldResult c = fit_surface_field(p.model, p.normals, p.contacts, R0, t0, o);
  const SurfaceFieldResult d = fit_surface_field(p.model, p.normals, p.contacts, R0, t0, dense);
  EXPECT_EQ(c.field.rotation(), R0);
  EXPECT_EQ(c.field.translation(), t0);
  EXPECT_EQ(d.field.rotation(), R0);
  worst = 0;
  for (Eigen::Index i = 0; i < p.model.rows(); ++i) {
    const Vec3 y = p.model.row(i).transpose();
    worst = std::max(worst, (c.field.displacement(y) - d.field.displacement(y)).norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(c.cost, c.cost_start);
}

TEST(SurfaceField, ACapOnTheCentresWidensTheirSpacingAndTheKernelWithIt) {
  // An organ-scale patch: 160 x 160 mm (0.026 m^2 and more on its slopes),
  // 2 mm samples (sanitizers: 4 mm); uncapped, 4 mm centres would number
  // ~1 700.
  const double step = test::kSanitized ? 0.004 : 0.002;
  const Patch p = make_patch(0.01, 0.08, step, 0.003);
  SurfaceFieldOptions o;
  o.max_centres = 300;
  const SurfaceFieldResult r = fit_surface_field(p.model, p.normals, p.contacts, Mat3::Identity(), Vec3::Zero(), o);
  std::printf("capped: %ld centres at %.1f mm, vertex RMS %.4f mm from %.4f mm\n",
              static_cast<long>(r.field.centres()), r.centre_spacing * 1e3, vertex_rms(r.field, p) * 1e3,
              before(p) * 1e3);
  EXPECT_LE(r.field.centres(), 300);
  EXPECT_GT(r.field.centres(), 150);  // the spacing grew to the cap, not far past it
  EXPECT_GT(r.centre_spacing, 2 * o.centre_spacing);
  EXPECT_NEAR(r.kernel_width / r.centre_spacing, o.kernel_width / o.centre_spacing, 1e-12);
  // A 3 mm bump of 10 mm width on wider centres: fitted to a fraction of it.
  EXPECT_LT(r.rms, 0.3e-3);
  EXPECT_LT(vertex_rms(r.field, p), 0.3 * before(p)) << before(p);
}

// A kidney (level 4: on level 3's ~7 mm facets the nearest-vertex planes
// cost the a-priori pose 7 x the slid start's), its top 40 % along `view` scanned (0.2 mm noise)
// after a smooth 4 mm displacement with a tangential part (Gaussian, 30 mm
// wide, centred on the scanned top) and then a rigid motion (R, t).
struct OrganCase {
  RegisterInput input;
  Points truth;
};

OrganCase organ_case(const Mat3& R, const Vec3& t) {
  OrganCase c;
  const geometry::TriangleMesh organ = geometry::make_organ(geometry::OrganShape::kidney, {4, 1.0});
  const auto n = static_cast<Eigen::Index>(organ.vertices.size());
  Points y(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) y.row(i) = organ.vertices[static_cast<size_t>(i)].transpose();
  const Vec3 view = Vec3(0.3, 0.2, 1).normalized();
  const Vec3 centre = y.colwise().mean().transpose();
  std::vector<double> h(static_cast<size_t>(n));
  Eigen::Index top = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    h[static_cast<size_t>(i)] = (y.row(i).transpose() - centre).dot(view);
    if (h[static_cast<size_t>(i)] > h[static_cast<size_t>(top)]) top = i;
  }
  std::vector<double> sorted = h;
  std::sort(sorted.begin(), sorted.end());
  const double cut = sorted[static_cast<size_t>(0.6 * static_cast<double>(n))];
  const Vec3 dir = (-0.8 * view + 0.6 * view.cross(Vec3::UnitX()).normalized()).normalized();
  c.truth.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 q = y.row(i).transpose();
    const Vec3 d = 0.004 * std::exp(-(q - Vec3(y.row(top).transpose())).squaredNorm() / (2 * 0.03 * 0.03)) * dir;
    c.truth.row(i) = (R * (q + d) + t).transpose();
  }
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.0002);
  std::vector<Eigen::RowVector3d> scan;
  for (Eigen::Index i = 0; i < n; ++i)
    if (h[static_cast<size_t>(i)] >= cut) scan.push_back(c.truth.row(i) + Eigen::RowVector3d(noise(rng), noise(rng), noise(rng)));
  c.input.fixed.resize(static_cast<Eigen::Index>(scan.size()), 3);
  for (size_t k = 0; k < scan.size(); ++k) c.input.fixed.row(static_cast<Eigen::Index>(k)) = scan[k];
  c.input.moving = y;
  c.input.triangles = organ.triangles;
  return c;
}

TEST(SurfaceMethod, ADeformationIsNotReadAsAMotionOfTheWholeOrganButAMisplacementIs) {
  RegisterOptions o;
  o.method = RegisterMethod::surface;
  o.start.max_seconds = 0;  // budget by evaluations: a loaded machine must not change the answer
  o.support.blend_inner = 0.005;
  o.support.blend_outer = 0.020;
  // Deformed in place: the start fits the bump with a slide; the a-priori
  // pose is kept, and beyond the blend the model stays where it was.
  {
    const OrganCase c = organ_case(Mat3::Identity(), Vec3::Zero());
    const RegisterOutcome r = register_sets(c.input, o);
    ASSERT_TRUE(r.ok) << r.error;
    std::printf("%s\n", r.detail.c_str());
    EXPECT_NE(r.detail.find("a-priori pose"), std::string::npos) << r.detail;
    int far = 0;
    double worst = 0;
    for (Eigen::Index i = 0; i < c.input.moving.rows(); ++i) {
      const Vec3 y = c.input.moving.row(i).transpose();
      if (r.transform.blend().distance(r.transform.global(y)) < r.transform.blend().outer()) continue;
      ++far;
      worst = std::max(worst, (Vec3(r.moved.row(i).transpose()) - y).norm());
    }
    EXPECT_GT(far, 100);
    EXPECT_LT(worst, 1e-12) << "m, far from the data";
  }
  // Misplaced by 12 deg and 8 mm: the start's pose wins by far.
  {
    const Mat3 R = Eigen::AngleAxisd(12 * M_PI / 180, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
    const OrganCase c = organ_case(R, Vec3(0.008, -0.003, 0.002));
    const RegisterOutcome r = register_sets(c.input, o);
    ASSERT_TRUE(r.ok) << r.error;
    std::printf("%s\n", r.detail.c_str());
    EXPECT_NE(r.detail.find("rigid start's pose"), std::string::npos) << r.detail;
    const double all = std::sqrt((r.moved - c.truth).rowwise().squaredNorm().mean());
    EXPECT_LT(all, 0.003) << "vertex RMS against the truth, whole organ";
  }
}

TEST(SurfaceField, BadOptionsAreRefused) {
  const Patch p = make_patch(0.006, 0.01, 0.002, 0);
  SurfaceFieldOptions o;
  o.max_centres = -1;
  EXPECT_THROW(fit_surface_field(p.model, p.normals, p.contacts, Mat3::Identity(), Vec3::Zero(), o),
               std::invalid_argument);
  o = {};
  o.kernel_width = 0;
  EXPECT_THROW(fit_surface_field(p.model, p.normals, p.contacts, Mat3::Identity(), Vec3::Zero(), o),
               std::invalid_argument);
}

}  // namespace
}  // namespace vfix::reg
