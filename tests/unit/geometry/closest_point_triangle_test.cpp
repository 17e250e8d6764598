// The exact point-triangle routine: regions, barycentrics, and agreement
// with an independent long-double reference on random, sliver and
// degenerate triangles.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

#include "geometry/point_triangle.hpp"

namespace vfix::geometry {
namespace {

const Vec3 A(0, 0, 0), B(1, 0, 0), C(0, 1, 0);

struct RegionCase {
  Vec3 p;
  Feature feature;
  uint8_t index;
  Vec3 point;
};

TEST(ClosestPointTriangle, ClassifiesEveryRegionOfARightTriangle) {
  const RegionCase cases[] = {
      {{0.2, 0.2, 0.5}, Feature::kFace, 0, {0.2, 0.2, 0}},
      {{0.2, 0.2, -0.5}, Feature::kFace, 0, {0.2, 0.2, 0}},
      {{-1, -1, 0.3}, Feature::kVertex, 0, A},
      {{2, -0.5, 0.1}, Feature::kVertex, 1, B},
      {{-0.5, 2, -0.1}, Feature::kVertex, 2, C},
      {{0.5, -1, 0.2}, Feature::kEdge, 0, {0.5, 0, 0}},   // edge a-b
      {{1, 1, 0.7}, Feature::kEdge, 1, {0.5, 0.5, 0}},    // edge b-c
      {{-1, 0.25, 0}, Feature::kEdge, 2, {0, 0.25, 0}},   // edge c-a
  };
  for (const RegionCase& c : cases) {
    const PointTriangleResult r = closest_on_triangle(c.p, A, B, C);
    EXPECT_EQ(r.feature, c.feature) << c.p.transpose();
    EXPECT_EQ(r.index, c.index) << c.p.transpose();
    EXPECT_LT((r.point - c.point).norm(), 1e-15) << c.p.transpose();
    EXPECT_NEAR(r.dist2, (c.p - c.point).squaredNorm(), 1e-15);
    const Vec3 from_bary = r.bary[0] * A + r.bary[1] * B + r.bary[2] * C;
    EXPECT_LT((from_bary - r.point).norm(), 1e-15) << "barycentrics reproduce the point";
    EXPECT_NEAR(r.bary[0] + r.bary[1] + r.bary[2], 1, 1e-15);
  }
}

// Reference: minimum over the face (projection, when inside) and the three
// segments, in binary128 (u = 1e-34: exact enough for slivers down to
// sin = 1e-15), without any region logic. Squared distances only (no sqrtq,
// no libquadmath).
__extension__ typedef __float128 quad;
struct Q {
  quad x, y, z;
  explicit Q(const Vec3& v) : x(static_cast<quad>(v.x())), y(static_cast<quad>(v.y())), z(static_cast<quad>(v.z())) {}
  Q(quad a, quad b, quad c) : x(a), y(b), z(c) {}
  Q operator-(const Q& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Q operator+(const Q& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Q operator*(quad s) const { return {x * s, y * s, z * s}; }
  quad dot(const Q& o) const { return x * o.x + y * o.y + z * o.z; }
  Q cross(const Q& o) const { return {y * o.z - z * o.y, z * o.x - x * o.z, x * o.y - y * o.x}; }
};

double reference_dist2(const Vec3& pd, const Vec3& ad, const Vec3& bd, const Vec3& cd) {
  const Q p(pd), a(ad), b(bd), c(cd);
  auto seg = [&](const Q& s, const Q& e) {
    const Q d = e - s;
    const quad l2 = d.dot(d);
    quad t = l2 > 0 ? d.dot(p - s) / l2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const Q r = p - (s + d * t);
    return r.dot(r);
  };
  quad best = std::min({seg(a, b), seg(b, c), seg(c, a)});
  const Q n = (b - a).cross(c - a);
  const quad n2 = n.dot(n);
  if (n2 > 0) {
    const Q q = p - n * (n.dot(p - a) / n2);
    const quad wa = n.dot((b - q).cross(c - q)), wb = n.dot((c - q).cross(a - q)), wc = n.dot((a - q).cross(b - q));
    if (wa >= 0 && wb >= 0 && wc >= 0) best = std::min(best, (p - q).dot(p - q));
  }
  return static_cast<double>(best);
}

// What double can promise for this triangle (point_triangle.hpp): a
// sliver's face answer is off by (u / sin_min)^2 relative; below
// sin_min = 1e-10 the edges answer, off by at most the sliver's width.
double tolerance(const Vec3& ad, const Vec3& bd, const Vec3& cd, double dref, double scale) {
  const Q a(ad), b(bd), c(cd);
  const Q n = (b - a).cross(c - a);
  double l2[3] = {static_cast<double>((b - a).dot(b - a)), static_cast<double>((c - b).dot(c - b)),
                  static_cast<double>((a - c).dot(a - c))};
  std::sort(l2, l2 + 3);
  const double n2 = static_cast<double>(n.dot(n));
  const double sin_min = l2[1] > 0 ? std::sqrt(n2 / (l2[1] * l2[2])) : 0;
  const double width = l2[2] > 0 ? std::sqrt(n2 / l2[2]) : 0;
  const double bound = sin_min >= 1e-10 ? dref * std::pow(4e-16 / sin_min, 2) : width;
  return 1e-12 * dref + 1e-14 * scale + bound;
}

void check_against_reference(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const char* what) {
  const PointTriangleResult r = closest_on_triangle(p, a, b, c);
  const double d = std::sqrt(r.dist2), dref = std::sqrt(reference_dist2(p, a, b, c));
  const double scale = std::max({a.norm(), b.norm(), c.norm(), p.norm()});
  ASSERT_NEAR(d, dref, tolerance(a, b, c, dref, scale)) << what << " p " << p.transpose();
  // The point is on the triangle: its barycentrics are a convex combination
  // that reproduces it.
  EXPECT_GE(std::min({r.bary[0], r.bary[1], r.bary[2]}), -1e-12) << what;
  EXPECT_NEAR(r.bary[0] + r.bary[1] + r.bary[2], 1, 1e-12) << what;
  const Vec3 from_bary = r.bary[0] * a + r.bary[1] * b + r.bary[2] * c;
  EXPECT_LT((from_bary - r.point).norm(), 1e-12 * scale) << what;
  EXPECT_NEAR(r.dist2, (p - r.point).squaredNorm(), 1e-12 * r.dist2 + 1e-30) << what;
}

TEST(ClosestPointTriangle, AgreesWithQuadReferenceOnRandomTriangles) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 1);
  auto rv = [&] { return Vec3(g(rng), g(rng), g(rng)); };
  for (int i = 0; i < 20000; ++i) check_against_reference(3 * rv(), rv(), rv(), rv(), "random");
}

TEST(ClosestPointTriangle, AgreesWithReferenceOnSliversAndNeedles) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  auto rv = [&] { return Vec3(g(rng), g(rng), g(rng)); };
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a = rv(), b = rv();
    const double eps = std::pow(10.0, -2 - 12 * u(rng));
    // Cap: the third vertex almost on the segment ab.
    const Vec3 c_cap = a + u(rng) * (b - a) + eps * rv();
    check_against_reference(rv(), a, b, c_cap, "cap sliver");
    // Needle: the third vertex almost on top of b.
    const Vec3 c_needle = b + eps * rv();
    check_against_reference(rv(), a, b, c_needle, "needle");
    // Above the sliver's interior, where only the face region is right.
    const Vec3 mid = (a + b + c_cap) / 3;
    check_against_reference(mid + 1e-3 * (b - a).cross(c_cap - a).normalized(), a, b, c_cap, "above sliver");
  }
}

TEST(ClosestPointTriangle, DegenerateTrianglesGiveTheNearestPointOfTheirSegmentOrPoint) {
  const Vec3 p(0.3, 0.8, -0.2);
  // Collinear: the segment from (0,0,0) to (2,0,0), the middle vertex inside.
  PointTriangleResult r = closest_on_triangle(p, Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0, 0));
  EXPECT_LT((r.point - Vec3(0.3, 0, 0)).norm(), 1e-15);
  EXPECT_NE(r.feature, Feature::kFace);
  // Two equal vertices: a segment.
  r = closest_on_triangle(p, Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0));
  EXPECT_LT((r.point - Vec3(0.3, 0, 0)).norm(), 1e-15);
  // All equal: a point.
  r = closest_on_triangle(p, Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1));
  EXPECT_EQ(r.point, Vec3(1, 1, 1));
  EXPECT_EQ(r.feature, Feature::kVertex);
  EXPECT_TRUE(std::isfinite(r.dist2));
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(r.bary[i]));
}

TEST(ClosestPointTriangle, ReferenceCheckCanFail) {
  // The reference and tolerance are strict enough to see a point moved by a
  // micrometre on a unit triangle: a self-test of the check above.
  const Vec3 p(0.2, 0.2, 1);
  const PointTriangleResult r = closest_on_triangle(p, A, B, C);
  const double ref = std::sqrt(reference_dist2(p + Vec3(0, 0, 1e-6), A, B, C));
  EXPECT_GT(std::abs(std::sqrt(r.dist2) - ref), 1e-12 * ref + 1e-14);
}

}  // namespace
}  // namespace vfix::geometry
