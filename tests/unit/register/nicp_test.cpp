// The nicp method (register/nicp.hpp): on a partial scan of an organ
// deformed by a smooth field with tangential parts, the field it fits
// recovers the normal displacement, is exactly zero beyond its support and
// keeps the moved organ unfolded (det J > 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "../concurrency/sanitizer_build.hpp"
#include "geometry/organ_generators.hpp"
#include "register/nicp.hpp"
#include "register/registration.hpp"

namespace vfix::reg {
namespace {

constexpr double kDeg = M_PI / 180;

struct Case {
  Points moving, normals, truth, truth_normals;  // a-priori vertices, their normals, where they really are
  std::vector<geometry::Triangle> triangles;
  Points scan;
};

Points vertex_normals(const Points& v, const std::vector<geometry::Triangle>& tris) {
  Points n = Points::Zero(v.rows(), 3);
  for (const geometry::Triangle& t : tris) {
    const Vec3 a = v.row(t[0]).transpose(), b = v.row(t[1]).transpose(), c = v.row(t[2]).transpose();
    const Eigen::RowVector3d f = (b - a).cross(c - a).transpose();
    for (uint32_t k : t) n.row(k) += f;
  }
  n.rowwise().normalize();
  return n;
}

// A lobe (80 mm), its top 40 % (by height along a view) scanned with
// `points` area-weighted points and 0.2 mm noise, after a smooth field of
// two Gaussian vector bumps (w = 25 mm) whose directions are mostly in the
// tangent plane of the scanned region: about 2.5 mm at most, more than half
// of it tangential.
Case make_case(int points) {
  Case c;
  const geometry::TriangleMesh organ = geometry::make_organ(geometry::OrganShape::lobe, {4, 1.0});
  const auto n = static_cast<Eigen::Index>(organ.vertices.size());
  c.moving.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) c.moving.row(i) = organ.vertices[static_cast<size_t>(i)].transpose();
  c.triangles = organ.triangles;
  c.normals = vertex_normals(c.moving, c.triangles);
  const Vec3 view = Vec3(0.2, -0.3, 1).normalized();
  const Vec3 centre = c.moving.colwise().mean().transpose();
  Vec3 top = centre;
  double best = -1;
  std::vector<double> h(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    h[static_cast<size_t>(i)] = (c.moving.row(i).transpose() - centre).dot(view);
    if (h[static_cast<size_t>(i)] > best) best = h[static_cast<size_t>(i)], top = c.moving.row(i).transpose();
  }
  std::vector<double> sorted = h;
  std::sort(sorted.begin(), sorted.end());
  const double cut = sorted[static_cast<size_t>(0.6 * static_cast<double>(n))];
  const Vec3 side = view.cross(Vec3(1, 0, 0)).normalized();
  const Vec3 p1 = top + 0.012 * side, p2 = top - 0.015 * side + 0.010 * view.cross(side);
  const Vec3 e1 = (0.0022 * side + 0.0008 * view), e2 = (0.0018 * view.cross(side) - 0.0010 * view);
  auto truth = [&](const Vec3& y) {
    const double w2 = 2 * 0.025 * 0.025;
    return Vec3(y + std::exp(-(y - p1).squaredNorm() / w2) * e1 + std::exp(-(y - p2).squaredNorm() / w2) * e2);
  };
  c.truth.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) c.truth.row(i) = truth(c.moving.row(i).transpose()).transpose();
  c.truth_normals = vertex_normals(c.truth, c.triangles);

  std::vector<geometry::Triangle> region;
  std::vector<double> cumulative;
  double area = 0;
  for (const geometry::Triangle& t : c.triangles) {
    if (h[t[0]] < cut || h[t[1]] < cut || h[t[2]] < cut) continue;
    const Vec3 a = c.moving.row(t[0]).transpose(), b = c.moving.row(t[1]).transpose(), d = c.moving.row(t[2]).transpose();
    area += 0.5 * (b - a).cross(d - a).norm();
    region.push_back(t);
    cumulative.push_back(area);
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.0002);
  c.scan.resize(points, 3);
  for (int k = 0; k < points; ++k) {
    const auto f = static_cast<size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * area) -
                                       cumulative.begin());
    const geometry::Triangle& t = region[std::min(f, region.size() - 1)];
    double s = u(rng), r = u(rng);
    if (s + r > 1) s = 1 - s, r = 1 - r;
    const Vec3 y = (1 - s - r) * c.moving.row(t[0]).transpose() + s * c.moving.row(t[1]).transpose() +
                   r * c.moving.row(t[2]).transpose();
    c.scan.row(k) = (truth(y) + Vec3(noise(rng), noise(rng), noise(rng))).transpose();
  }
  return c;
}

struct Errors {
  double rms = 0, normal = 0, tangential = 0;
  int count = 0;
};

// Against the truth, over the vertices within 10 mm of the scan.
Errors in_region(const Case& c, const Points& moved) {
  Errors e;
  for (Eigen::Index i = 0; i < moved.rows(); ++i) {
    const double d = (c.scan.rowwise() - c.truth.row(i)).rowwise().norm().minCoeff();
    if (d > 0.010) continue;
    const Vec3 err = (moved.row(i) - c.truth.row(i)).transpose();
    const double en = err.dot(c.truth_normals.row(i).transpose());
    e.rms += err.squaredNorm();
    e.normal += en * en;
    e.tangential += err.squaredNorm() - en * en;
    ++e.count;
  }
  const double k = std::max(e.count, 1);
  e.rms = std::sqrt(e.rms / k), e.normal = std::sqrt(e.normal / k), e.tangential = std::sqrt(e.tangential / k);
  return e;
}

Points apply(const LocalField& f, const Points& p) {
  Points out(p.rows(), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) out.row(i) = f.apply(Vec3(p.row(i).transpose())).transpose();
  return out;
}

const int kPoints = test::kSanitized ? 500 : 2000;

// The fit on its own, from the a-priori placement (no start: what is tested
// is the field).
LocalFitResult fit(const Case& c, const RegisterOptions& o) {
  static const Eigen::VectorXd no_area;
  const double spacing = median_spacing(c.scan);
  const LocalFitInput in{c.scan, c.moving, c.normals, no_area, c.triangles,
                         support_radii(o.support, spacing), spacing, o};
  return fit_nicp(in);
}

TEST(Nicp, RecoversTheNormalMotionOfAPartialScanAndKeepsTheOrganUnfolded) {
  const Case c = make_case(kPoints);
  RegisterOptions o;
  o.method = RegisterMethod::nicp;
  const LocalFitResult r = fit(c, o);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_NE(r.field, nullptr);
  const auto* local = dynamic_cast<const NicpLocalField*>(r.field.get());
  ASSERT_NE(local, nullptr);
  EXPECT_STREQ(local->kind(), "nicp field");

  const Points moved = apply(*local, c.moving);
  const Errors before = in_region(c, c.moving), after = in_region(c, moved);
  std::printf("nicp: in-region %.3f mm (normal %.3f, tangential %.3f), a priori %.3f (%.3f, %.3f), %d vertices\n",
              after.rms * 1e3, after.normal * 1e3, after.tangential * 1e3, before.rms * 1e3, before.normal * 1e3,
              before.tangential * 1e3, after.count);
  ASSERT_GT(after.count, 100);
  // The case moves the region by millimetres, mostly tangentially.
  ASSERT_GT(before.rms, 1.2e-3);
  ASSERT_GT(before.tangential, before.normal);
  // The data determine the normal part: the fit must take it (a field that
  // does nothing, or fits the noise, leaves ~0.8 mm).
  EXPECT_LT(after.normal, 0.25e-3) << "normal " << after.normal * 1e3 << " mm, a priori " << before.normal * 1e3;
  EXPECT_LT(after.rms, 0.8 * before.rms) << "in-region RMS " << after.rms * 1e3 << " mm, a priori "
                                          << before.rms * 1e3 << " (tangential " << after.tangential * 1e3
                                          << ")";
  EXPECT_EQ(r.R, Mat3::Identity());
  EXPECT_EQ(r.t, Vec3::Zero());

  // det J of y -> y + d(y) by central differences at every vertex.
  const double step = 1e-5;
  double worst = INFINITY;
  for (Eigen::Index i = 0; i < c.moving.rows(); ++i) {
    const Vec3 y = c.moving.row(i).transpose();
    Mat3 J;
    for (int a = 0; a < 3; ++a) {
      Vec3 dy = Vec3::Zero();
      dy(a) = step;
      J.col(a) = (local->apply(y + dy) - local->apply(y - dy)) / (2 * step);
    }
    worst = std::min(worst, J.determinant());
  }
  EXPECT_GT(worst, 0.5) << "the field folds or crushes the organ";
}

TEST(Nicp, TheFieldIsExactlyZeroBeyondItsSupport) {
  const Case c = make_case(kPoints);
  RegisterOptions o;
  const LocalFitResult r = fit(c, o);
  ASSERT_TRUE(r.ok) << r.error;
  const auto* local = dynamic_cast<const NicpLocalField*>(r.field.get());
  ASSERT_NE(local, nullptr);
  const NicpField& f = local->field();
  ASSERT_GT(f.centres(), 3u);
  EXPECT_GT(f.max_amplitude(), 0.5e-3) << "the fit did not move anything: the test below proves nothing";
  const NicpOptions defaults;
  EXPECT_EQ(f.support(), defaults.support);
  int beyond = 0, within = 0;
  for (Eigen::Index i = 0; i < c.moving.rows(); ++i) {
    const Vec3 y = c.moving.row(i).transpose();
    double nearest = INFINITY;
    for (const Vec3& k : f.centre_points()) nearest = std::min(nearest, (y - k).norm());
    if (nearest >= f.support()) {
      ++beyond;
      ASSERT_EQ(f.displacement(y), Vec3::Zero()) << "vertex " << i << ", " << nearest * 1e3 << " mm from a centre";
      ASSERT_EQ(local->apply(y), y);
    } else if (nearest < 0.5 * f.support()) {
      within += f.displacement(y).norm() > 0;
    }
  }
  EXPECT_GT(beyond, 200) << "the case has no vertex beyond the support: it tests nothing";
  EXPECT_GT(within, 50);
  EXPECT_EQ(wendland_c2(1.0), 0.0);
  EXPECT_EQ(wendland_c2(0.0), 1.0);
  EXPECT_GT(wendland_c2(0.999), 0.0);
}

// Through register_sets: the dispatch, the rigid start in front of it and the
// blend behind it; with a rigid offset the start has to undo.
struct Offset {
  Case c;
  RegisterInput in;
};
Offset make_offset_case() {
  Offset o{make_case(kPoints), {}};
  const Mat3 R = Eigen::AngleAxisd(8 * kDeg, Vec3(1, 2, -0.5).normalized()).toRotationMatrix();
  const Vec3 t(0.004, -0.003, 0.002);
  o.c.scan = (o.c.scan * R.transpose()).rowwise() + t.transpose();
  o.c.truth = (o.c.truth * R.transpose()).rowwise() + t.transpose();
  o.c.truth_normals = o.c.truth_normals * R.transpose();
  o.in.fixed = o.c.scan;
  o.in.moving = o.c.moving;
  o.in.triangles = o.c.triangles;
  return o;
}

TEST(Nicp, RegisterSetsRunsItAfterTheRigidStart) {
  const Offset k = make_offset_case();
  RegisterOptions o;
  o.method = RegisterMethod::nicp;
  o.start.max_seconds = 0;  // budget by evaluations: a loaded machine must not change the answer
  const RegisterOutcome out = register_sets(k.in, o);
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_STREQ(out.transform.local_kind(), "nicp field");
  const Errors e = in_region(k.c, out.moved);
  // The rigid part alone, as the `rigid` method would leave it.
  Points placed(k.c.moving.rows(), 3);
  for (Eigen::Index i = 0; i < k.c.moving.rows(); ++i)
    placed.row(i) = out.transform.global(Vec3(k.c.moving.row(i).transpose())).transpose();
  const Errors rigid = in_region(k.c, placed);
  std::printf("%s\nnicp after the start: in-region %.3f mm (normal %.3f, tangential %.3f); its global part alone "
              "%.3f (normal %.3f, tangential %.3f)\n",
              out.detail.c_str(), e.rms * 1e3, e.normal * 1e3, e.tangential * 1e3, rigid.rms * 1e3,
              rigid.normal * 1e3, rigid.tangential * 1e3);
  // An 8 degree offset: the a-priori placement must not win (its field would
  // absorb the rotation as a slide of millimetres).
  EXPECT_GT(Eigen::AngleAxisd(out.transform.rotation()).angle(), 4 * kDeg) << out.detail;
  EXPECT_LT(e.normal, 0.3e-3) << out.detail;
  // The tangential error is the start's (a slide the scan cannot see): the
  // field must not add to it much, and the whole must beat the a priori.
  EXPECT_LT(e.rms, 1.1 * rigid.rms) << out.detail;
  EXPECT_LT(e.rms, 0.5 * in_region(k.c, k.c.moving).rms) << out.detail;
}

// The choice between the start and the a-priori placement, forced both ways:
// undoing the start composes to the identity, keeping it leaves the start.
TEST(Nicp, TheRigidStartIsKeptOrUndoneAsAWhole) {
  const Offset k = make_offset_case();
  RegisterOptions o;
  o.method = RegisterMethod::nicp;
  o.start.max_seconds = 0;
  o.start.max_evaluations = 500;  // any start that moves will do here
  auto options = std::make_shared<NicpOptions>();
  options->prefer_apriori = 1e9;  // always the a-priori placement
  o.nicp = options;
  const RegisterOutcome undone = register_sets(k.in, o);
  ASSERT_TRUE(undone.ok) << undone.error;
  EXPECT_GT(Eigen::AngleAxisd(undone.start.R).angle(), 4 * kDeg) << "the start did not move: this tests nothing";
  EXPECT_LT((undone.transform.rotation() - Mat3::Identity()).norm(), 1e-12);
  EXPECT_LT(undone.transform.translation().norm(), 1e-12);
  EXPECT_NE(undone.detail.find("a-priori placement"), std::string::npos) << undone.detail;

  options->prefer_apriori = 0;  // always the start
  const RegisterOutcome kept = register_sets(k.in, o);
  ASSERT_TRUE(kept.ok) << kept.error;
  EXPECT_LT((kept.transform.rotation() - kept.start.R).norm(), 1e-12);
  EXPECT_EQ(kept.detail.find("a-priori placement"), std::string::npos) << kept.detail;
}

}  // namespace
}  // namespace vfix::reg
