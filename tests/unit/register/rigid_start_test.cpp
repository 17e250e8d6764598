// The robust rigid start (engine/register/rigid_start.hpp) on partial scans:
// a cap of 20-60 % of a closed organ-like mesh or of the phantom, 2 000
// points, 0.2 mm noise, misaligned by up to 30 deg and 20 mm. It must find
// the pose and say converged; on a sphere it must say ambiguous; beyond its
// box it must not say converged. Times are printed, never asserted (a loaded
// machine must not fail a unit test). Under the sanitizers (10-20 x
// slower) the seeded sets shrink and the A/B is skipped; every case that
// runs is the release build's, bit for bit.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <random>
#include <vector>

#include "../concurrency/sanitizer_build.hpp"
#include "geometry/closest_mesh.hpp"
#include "geometry/coherent_closest.hpp"
#include "geometry/large_mesh_generator.hpp"
#include "geometry/phantom_generator.hpp"
#include "geometry/shape_generators.hpp"
#include "register/rigid_start.hpp"

namespace vfix::reg {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// An organ-like closed mesh: an icosphere stretched to 120 x 80 x 60 mm,
// with three smooth bulges and a dent so that no cap has a symmetry.
geometry::TriangleMesh make_organ() {
  geometry::TriangleMesh m = geometry::make_icosphere(1.0, 4);
  const Vec3 radii(0.060, 0.040, 0.030);
  struct Bump {
    Vec3 u;
    double a, w;
  };
  const Bump bumps[] = {{Vec3(0.6, 0.6, 0.5).normalized(), 0.18, 0.35},
                        {Vec3(-0.7, 0.2, 0.7).normalized(), 0.12, 0.25},
                        {Vec3(0.1, -0.8, 0.6).normalized(), -0.10, 0.30},
                        {Vec3(-0.3, -0.4, -0.85).normalized(), 0.15, 0.40}};
  for (Vec3& v : m.vertices) {
    const Vec3 u = v.normalized();
    double s = 1;
    for (const Bump& b : bumps) s += b.a * std::exp(-(u - b.u).squaredNorm() / (2 * b.w * b.w));
    v = s * u.cwiseProduct(radii);
  }
  return m;
}

struct Case {
  Points scan;              // T*(samples) + noise
  std::vector<Vec3> clean;  // the samples, model frame, no noise
  Mat3 R;                   // T*(y) = R (y - c0) + c0 + t
  Vec3 t;
  Vec3 c0;
};

// A cap of share `coverage` of the mesh's area seen from direction `view`,
// sampled area-weighted with n points.
std::vector<Vec3> sample_cap(const geometry::TriangleMesh& m, const Vec3& view, double coverage, int n,
                             std::mt19937_64& rng) {
  Vec3 centre = Vec3::Zero();
  for (const Vec3& v : m.vertices) centre += v;
  centre /= static_cast<double>(m.vertices.size());
  struct Tri {
    double h, area;
    size_t i;
  };
  std::vector<Tri> tris;
  double total = 0;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    tris.push_back({((a + b + c) / 3 - centre).dot(view), area, i});
    total += area;
  }
  std::sort(tris.begin(), tris.end(), [](const Tri& x, const Tri& y) { return x.h > y.h; });
  std::vector<double> cum;
  std::vector<size_t> pick;
  double acc = 0;
  for (const Tri& t : tris) {
    if (acc >= coverage * total) break;
    acc += t.area;
    cum.push_back(acc);
    pick.push_back(t.i);
  }
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Vec3> out;
  for (int k = 0; k < n; ++k) {
    const size_t j = static_cast<size_t>(std::lower_bound(cum.begin(), cum.end(), U(rng) * acc) - cum.begin());
    const auto& t = m.triangles[pick[std::min(j, pick.size() - 1)]];
    double r1 = U(rng), r2 = U(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    out.push_back(a + r1 * (b - a) + r2 * (c - a));
  }
  return out;
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  Vec3 v(N(rng), N(rng), N(rng));
  return v.normalized();
}

Case make_case(const geometry::TriangleMesh& m, const Vec3& view, double coverage, double angle, double offset,
               std::mt19937_64& rng, int n = 2000, double noise = 0.0002) {
  Case c;
  c.clean = sample_cap(m, view, coverage, n, rng);
  c.c0 = Vec3::Zero();
  for (const Vec3& p : c.clean) c.c0 += p;
  c.c0 /= static_cast<double>(c.clean.size());
  c.R = Eigen::AngleAxisd(angle, random_unit(rng)).toRotationMatrix();
  c.t = offset * random_unit(rng);
  std::normal_distribution<double> N(0, noise);
  c.scan.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    const Vec3 y = c.R * (c.clean[static_cast<size_t>(i)] - c.c0) + c.c0 + c.t;
    c.scan.row(i) = (y + Vec3(N(rng), N(rng), N(rng))).transpose();
  }
  return c;
}

struct Error {
  double angle;  // rad, of R* R^T
  double patch;  // m, max over the scan's clean samples of |T(y) - T*(y)|
};

Error pose_error(const RigidStartResult& r, const Case& c) {
  Error e{Eigen::AngleAxisd(c.R * r.R.transpose()).angle(), 0};
  for (const Vec3& y : c.clean) {
    const Vec3 truth = c.R * (y - c.c0) + c.c0 + c.t;
    e.patch = std::max(e.patch, (r.apply(y) - truth).norm());
  }
  return e;
}

// No wall-clock stop in the tests: the budget is the evaluation count, so a
// loaded machine (or ASan) gives the same search as an idle one.
RigidStartOptions test_options() {
  RigidStartOptions o;
  o.max_seconds = 0;
  return o;
}

struct Surface {
  std::shared_ptr<const geometry::ClosestMesh> mesh;
  std::unique_ptr<geometry::CoherentClosest> query;
  explicit Surface(const geometry::TriangleMesh& m)
      : mesh(geometry::ClosestMesh::build(m)), query(std::make_unique<geometry::CoherentClosest>(mesh)) {}
};

struct Stats {
  int cases = 0, converged = 0, within = 0, misled = 0;  // misled: converged but outside the tolerance
  double worst_angle = 0, worst_patch = 0, total_s = 0, max_s = 0, total_cpu = 0, max_cpu = 0;
  int max_evaluations = 0;
};

// Seeded cases on two shapes: the organ seen from anywhere, the phantom
// from above (a slab: its sides are not scanned). With `bulge` the scan is
// also deformed (a 2.5 mm Gaussian bulge, 15 mm wide, at a scan point):
// the rigid truth stays T*, and the tolerance doubles.
Stats run_cases(StartAlgorithm algorithm, int first, int last, double bulge, bool print) {
  static const geometry::TriangleMesh organ = make_organ();
  static const geometry::TriangleMesh phantom = geometry::make_phantom(geometry::PhantomParams{});
  static const geometry::TriangleMesh bumpy =
      geometry::make_large_mesh({20000, geometry::SurfaceKind::kBumpy, 0.030, 0.002, 9});
  static const Surface s_organ(organ), s_phantom(phantom), s_bumpy(bumpy);
  RigidStartOptions o = test_options();
  o.algorithm = algorithm;
  const double tol_angle = (bulge > 0 ? 2 : 1) * kDeg, tol_patch = bulge > 0 ? 0.002 : 0.001;
  Stats st;
  for (int seed = first; seed <= last; ++seed) {
    std::mt19937_64 rng(static_cast<uint64_t>(seed) * 7919u);
    std::uniform_real_distribution<double> U(0, 1);
    const bool on_phantom = seed % 4 == 0, on_bumpy = seed % 4 == 2;
    const Vec3 view = on_phantom ? (Vec3(0, 0, 1) + 0.3 * random_unit(rng)).normalized() : random_unit(rng);
    const double coverage = on_phantom ? 0.2 + 0.1 * U(rng) : 0.2 + 0.4 * U(rng);
    const double angle = 30 * kDeg * U(rng);
    const double offset = 0.020 * std::cbrt(U(rng));
    const geometry::TriangleMesh& mesh = on_phantom ? phantom : on_bumpy ? bumpy : organ;
    const Surface& surface = on_phantom ? s_phantom : on_bumpy ? s_bumpy : s_organ;
    Case c = make_case(mesh, view, coverage, angle, offset, rng);
    if (bulge > 0) {
      const Vec3 p0 = c.clean[c.clean.size() / 2];
      for (size_t i = 0; i < c.clean.size(); ++i) {
        const Vec3 d = bulge * std::exp(-(c.clean[i] - p0).squaredNorm() / (2 * 0.015 * 0.015)) * view;
        c.scan.row(static_cast<Eigen::Index>(i)) += (c.R * d).transpose();
      }
    }
    const std::clock_t cpu0 = std::clock();
    const RigidStartResult r = rigid_start(c.scan, *surface.query, o);
    const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;  // one thread: the call's CPU time
    st.total_cpu += cpu;
    st.max_cpu = std::max(st.max_cpu, cpu);
    const Error e = pose_error(r, c);
    const bool ok = e.angle <= tol_angle && e.patch <= tol_patch;
    ++st.cases;
    st.converged += r.status == StartStatus::converged;
    st.within += ok;
    st.misled += r.status == StartStatus::converged && !ok;
    if (r.status == StartStatus::converged) {
      st.worst_angle = std::max(st.worst_angle, e.angle);
      st.worst_patch = std::max(st.worst_patch, e.patch);
    }
    st.total_s += r.seconds;
    st.max_s = std::max(st.max_s, r.seconds);
    st.max_evaluations = std::max(st.max_evaluations, r.evaluations);
    if (print)
      std::printf("%s seed %2d %-7s cov %.2f mis %5.1f deg %5.1f mm -> %-9s err %.3f deg %.3f mm  cost %.3g"
                  " second %.3g inl %.2f evals %d minima %d it %d %.3f s  %s\n",
                  name(algorithm), seed, on_phantom ? "phantom" : on_bumpy ? "bumpy" : "organ", coverage, angle / kDeg, offset * 1e3,
                  name(r.status), e.angle / kDeg, e.patch * 1e3, r.cost, r.second_cost, r.inlier_share,
                  r.evaluations, r.distinct_minima, r.refine_iterations, r.seconds, r.detail.c_str());
  }
  std::printf("%s%s: converged %d/%d, within %.0f deg / %.0f mm %d/%d, misled %d; worst converged %.3f deg "
              "%.3f mm; wall mean %.3f s max %.3f s, CPU mean %.3f s max %.3f s at 2000 points; max evaluations %d\n",
              name(algorithm), bulge > 0 ? " (bulge)" : "", st.converged, st.cases, tol_angle / kDeg,
              tol_patch * 1e3, st.within, st.cases, st.misled, st.worst_angle / kDeg, st.worst_patch * 1e3,
              st.total_s / st.cases, st.max_s, st.total_cpu / st.cases, st.max_cpu, st.max_evaluations);
  return st;
}

// The recovered pose to within 1 deg and 1 mm over the patch, status
// converged, and never converged when wrong.
TEST(RigidStart, RecoversPartialScanMisalignedUpTo30DegAnd20mm) {
  const Stats st = run_cases(StartAlgorithm::mlsl_lds_bobyqa, 1, test::kSanitized ? 6 : 20, 0, true);
  EXPECT_GE(st.converged, st.cases - 1);
  EXPECT_GE(st.within, st.cases - 1);
  EXPECT_EQ(st.misled, 0);
  EXPECT_LE(st.max_evaluations, RigidStartOptions{}.max_evaluations);
}

// The same with the scan deformed (a 2 mm bulge): 2 deg / 2 mm.
TEST(RigidStart, RecoversDeformedPartialScan) {
  const Stats st = run_cases(StartAlgorithm::mlsl_lds_bobyqa, 21, test::kSanitized ? 23 : 30, 0.002, true);
  EXPECT_GE(st.converged, st.cases - 1);
  EXPECT_GE(st.within, st.cases - 1);
  // A bulge on a small cap reads partly as a tilt: a rigid fit cannot tell
  // them apart (that is the non-rigid stage's job), so one case may
  // converge just beyond 2 deg.
  EXPECT_LE(st.misled, 1);
}

// The control: ICP from the identity alone must fail a share of the same
// cases (else they are too easy to prove the global phase). Then the A/B of NLopt's other global
// methods at the same budget, printed for docs/registration.md; each must
// at least never be misled.
TEST(RigidStart, LocalOnlyFailsWhereTheGlobalSearchDoesNot) {
  const Stats local = run_cases(StartAlgorithm::local_only, 1, 20, 0, true);
  EXPECT_LE(local.within, local.cases - 4) << "the cases are too easy: ICP from the identity solves them";
  // (local.misled is printed, not bounded: one candidate alone cannot see a
  // second minimum, so ICP from the identity claims convergence in a wrong
  // basin. That is why the status needs the global phase.)
  if (test::kSanitized) return;
  for (StartAlgorithm a : {StartAlgorithm::direct_l, StartAlgorithm::crs2_lm}) {
    const Stats st = run_cases(a, 1, 8, 0, false);
    EXPECT_EQ(st.misled, 0) << name(a);
  }
}

// A cap of a sphere: any rotation about its centre fits as well.
TEST(RigidStart, SphereIsAmbiguous) {
  const geometry::TriangleMesh sphere = geometry::make_icosphere(0.040, 4);
  const Surface s(sphere);
  for (int seed = 1; seed <= 3; ++seed) {
    std::mt19937_64 rng(static_cast<uint64_t>(seed) * 104729u);
    const Case c = make_case(sphere, random_unit(rng), 0.4, 12 * kDeg, 0.010, rng);
    const RigidStartResult r = rigid_start(c.scan, *s.query, test_options());
    std::printf("sphere seed %d -> %s cost %.3g second %.3g minima %d: %s\n", seed, name(r.status), r.cost,
                r.second_cost, r.distinct_minima, r.detail.c_str());
    EXPECT_EQ(r.status, StartStatus::ambiguous) << r.detail;
    EXPECT_GT(r.second_cost, 0);
    EXPECT_LT(r.second_cost, 1.3 * r.cost);
  }
}

// The tie rule: a sphere's cap already in place (1 mm off) has the identity
// among its equal minima; the a-priori placement is kept, not flagged.
// Without the rule the same case is ambiguous.
TEST(RigidStart, IdentityAmongEqualMinimaIsKept) {
  const geometry::TriangleMesh sphere = geometry::make_icosphere(0.040, 4);
  const Surface s(sphere);
  std::mt19937_64 rng(77);
  const Case c = make_case(sphere, random_unit(rng), 0.4, 0.5 * kDeg, 0.001, rng);
  const RigidStartResult r = rigid_start(c.scan, *s.query, test_options());
  std::printf("sphere in place -> %s angle %.2f deg t %.2f mm: %s\n", name(r.status), r.angle / kDeg,
              r.t.norm() * 1e3, r.detail.c_str());
  EXPECT_EQ(r.status, StartStatus::converged) << r.detail;
  EXPECT_LT(r.angle, 5 * kDeg);
  EXPECT_LT(r.t.norm(), 0.005);
  EXPECT_NE(r.detail.find("a-priori placement"), std::string::npos) << r.detail;
  RigidStartOptions no_rule = test_options();
  no_rule.prefer_identity = false;
  EXPECT_EQ(rigid_start(c.scan, *s.query, no_rule).status, StartStatus::ambiguous);
}

// Beyond the box (60 mm away, or 70 deg): never converged.
TEST(RigidStart, FarOutsideTheBoxIsNotConverged) {
  const geometry::TriangleMesh organ = make_organ();
  const Surface s(organ);
  for (int seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(static_cast<uint64_t>(seed) * 15485863u);
    const bool rotate = seed % 2 == 0;
    const Case c = make_case(organ, random_unit(rng), 0.4, rotate ? 70 * kDeg : 5 * kDeg, rotate ? 0.005 : 0.060, rng);
    const RigidStartResult r = rigid_start(c.scan, *s.query, test_options());
    std::printf("far seed %d (%s) -> %s inl %.2f cost %.3g: %s\n", seed, rotate ? "70 deg" : "60 mm", name(r.status),
                r.inlier_share, r.cost, r.detail.c_str());
    EXPECT_TRUE(r.status == StartStatus::on_bound || r.status == StartStatus::poor_fit) << name(r.status);
  }
}

// A scan of another shape (a torus) on the organ: it fits nowhere.
TEST(RigidStart, AnotherShapeIsPoorFit) {
  const geometry::TriangleMesh organ = make_organ();
  const Surface s(organ);
  const geometry::TriangleMesh torus = geometry::make_torus(0.040, 0.012, 64, 24);
  std::mt19937_64 rng(5);
  const Case c = make_case(torus, Vec3(0, 0, 1), 0.5, 0, 0, rng);
  const RigidStartResult r = rigid_start(c.scan, *s.query, test_options());
  std::printf("torus on organ -> %s inl %.2f: %s\n", name(r.status), r.inlier_share, r.detail.c_str());
  EXPECT_EQ(r.status, StartStatus::poor_fit) << r.detail;
}

// The same input gives the same pose, to the bit, whatever ran before
// (CRS2 draws random numbers: NLopt's generator is seeded per call).
TEST(RigidStart, SameInputSameResult) {
  const geometry::TriangleMesh organ = make_organ();
  const Surface s(organ);
  std::mt19937_64 rng(11);
  const Case c = make_case(organ, random_unit(rng), 0.3, 20 * kDeg, 0.015, rng, 500);
  for (StartAlgorithm a : {StartAlgorithm::mlsl_lds_bobyqa, StartAlgorithm::crs2_lm}) {
    RigidStartOptions o = test_options();
    o.algorithm = a;
    o.max_evaluations = 300;
    const RigidStartResult r1 = rigid_start(c.scan, *s.query, o);
    const RigidStartResult r2 = rigid_start(c.scan, *s.query, o);
    EXPECT_EQ(r1.evaluations, r2.evaluations) << name(a);
    EXPECT_EQ((r1.R - r2.R).cwiseAbs().maxCoeff(), 0.0) << name(a);
    EXPECT_EQ((r1.t - r2.t).cwiseAbs().maxCoeff(), 0.0) << name(a);
    EXPECT_EQ(r1.cost, r2.cost) << name(a);
  }
}

// No search without data, and a clear reason.
TEST(RigidStart, TooFewPointsIsNotRun) {
  const Surface s(make_organ());
  Points few(3, 3);
  few.setZero();
  const RigidStartResult r = rigid_start(few, *s.query);
  EXPECT_EQ(r.status, StartStatus::not_run);
  EXPECT_NE(r.detail.find("at least 6"), std::string::npos) << r.detail;
  RigidStartOptions bad;
  bad.trim = 2;
  const RigidStartResult r2 = rigid_start(Points::Random(100, 3) * 0.01, *s.query, bad);
  EXPECT_EQ(r2.status, StartStatus::not_run);
  EXPECT_NE(r2.detail.find("trim"), std::string::npos) << r2.detail;
}

}  // namespace
}  // namespace vfix::reg
