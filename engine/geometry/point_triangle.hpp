// The closest point of one triangle to a query point, in double, with the
// feature it lies on (face interior, edge i, vertex i) and its barycentrics.
// Every closest-point backend ends in this routine, so they agree exactly.
//
// Well-shaped triangles take Ericson's Voronoi-region walk (Real-Time
// Collision Detection, 5.1.5): a handful of dot products, early exits, no
// square root. Its regions are decided from products of dot products whose
// cancellation grows as 1/sin^2 of the smallest angle, so slivers and
// degenerate triangles (sin^2 below kSliverSin2) take a slower path that
// cannot divide by a vanishing area: the nearest of the three edge segments,
// and the face interior only when the projection onto a well-defined plane
// falls inside. Error bound of that path: (u / sin)^2 relative to the
// distance (the plane's tilt), or below sin = 1e-10 the sliver's width
// (edges only), u = 2^-53. Near region boundaries either path may pick the neighbouring
// region; the point and distance are continuous across those boundaries, so
// the answer moves by rounding only.
//
// Header-only and inline: it is the inner loop of every backend, which all
// query the same precomputed TriangleRecords (ClosestMesh), so they compute
// bit for bit the same thing.
// [thread-safe, real-time safe] pure functions.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "geometry/closest_point.hpp"

namespace vfix::geometry {

struct PointTriangleResult {
  Vec3 point;         // on the triangle
  double dist2;       // |p - point|^2
  double bary[3];     // of point, in (a, b, c)
  Feature feature;    // kFace, kEdge or kVertex
  uint8_t index;      // edge i = (v_i, v_(i+1)%3), vertex i
};

// sin^2 of the smallest angle below which a triangle is a sliver. At 1e-6
// Ericson's barycentrics lose at most ~1e-10 relative (u / sin^2).
inline constexpr double kSliverSin2 = 1e-6;
// sin^2 of the smallest angle below which a sliver's face interior is not
// trusted (see sliver_closest).
inline constexpr double kPlaneSin2 = 1e-20;

namespace detail {

inline PointTriangleResult vertex_result(const Vec3& p, const Vec3& v, uint8_t i) noexcept {
  PointTriangleResult r;
  r.point = v;
  r.dist2 = (p - v).squaredNorm();
  r.bary[0] = r.bary[1] = r.bary[2] = 0;
  r.bary[i] = 1;
  r.feature = Feature::kVertex;
  r.index = i;
  return r;
}

// Edge i from vertex i (s) to vertex i+1 (e) at parameter t in (0, 1).
inline PointTriangleResult edge_result(const Vec3& p, const Vec3& s, const Vec3& e, double t,
                                       uint8_t i) noexcept {
  PointTriangleResult r;
  r.point = s + t * (e - s);
  r.dist2 = (p - r.point).squaredNorm();
  r.bary[0] = r.bary[1] = r.bary[2] = 0;
  r.bary[i] = 1 - t;
  r.bary[(i + 1) % 3] = t;
  r.feature = Feature::kEdge;
  r.index = i;
  return r;
}

// Nearest point of segment i (s -> e): a vertex at either end, else the edge.
inline PointTriangleResult segment_result(const Vec3& p, const Vec3& s, const Vec3& e,
                                          uint8_t i) noexcept {
  const Vec3 d = e - s;
  const double len2 = d.squaredNorm();
  const double num = d.dot(p - s);
  if (num <= 0 || len2 == 0) return vertex_result(p, s, i);
  if (num >= len2) return vertex_result(p, e, static_cast<uint8_t>((i + 1) % 3));
  return edge_result(p, s, e, num / len2, i);
}

// Slivers and degenerate triangles: see the file comment.
inline PointTriangleResult sliver_closest(const Vec3& p, const Vec3& a, const Vec3& b,
                                          const Vec3& c) noexcept {
  const Vec3* v[3] = {&a, &b, &c};
  PointTriangleResult best = segment_result(p, a, b, 0);
  for (uint8_t i = 1; i < 3; ++i) {
    const PointTriangleResult r = segment_result(p, *v[i], *v[(i + 1) % 3], i);
    if (r.dist2 < best.dist2) best = r;
  }
  // The face interior: the normal from the two longest edges (the best
  // conditioned cross product), barycentrics as signed sub-areas.
  const Vec3 ab = b - a, bc = c - b, ca = a - c;
  const double l0 = ab.squaredNorm(), l1 = bc.squaredNorm(), l2 = ca.squaredNorm();
  Vec3 n;
  if (l0 <= l1 && l0 <= l2) n = bc.cross(ca);       // ab shortest
  else if (l1 <= l0 && l1 <= l2) n = ca.cross(ab);  // bc shortest
  else n = ab.cross(bc);                            // ca shortest
  // The plane of a sliver is known to u / sin(theta_min) in angle; below
  // sin = 1e-10 that tilt would cost more than the edges' bound (the
  // sliver's width, <= 1e-10 of its edges), so the edges answer alone.
  const double n2 = n.squaredNorm();
  const double lmax = std::max({l0, l1, l2});
  const double lmid = l0 + l1 + l2 - lmax - std::min({l0, l1, l2});
  if (!(n2 > kPlaneSin2 * lmax * lmid) || !std::isfinite(n2)) return best;
  const double h = n.dot(p - a) / n2;
  const Vec3 q = p - h * n;  // projection onto the plane
  const double wa = n.dot((b - q).cross(c - q));
  const double wb = n.dot((c - q).cross(a - q));
  const double wc = n.dot((a - q).cross(b - q));
  if (!(wa > 0 && wb > 0 && wc > 0)) return best;
  const double s = wa + wb + wc;
  PointTriangleResult f;
  f.bary[0] = wa / s;
  f.bary[1] = wb / s;
  f.bary[2] = wc / s;
  f.point = f.bary[0] * a + f.bary[1] * b + f.bary[2] * c;
  f.dist2 = (p - f.point).squaredNorm();
  f.feature = Feature::kFace;
  f.index = 0;
  return f.dist2 < best.dist2 ? f : best;
}

}  // namespace detail

// A triangle with what every query of it would recompute: the Gram matrix
// of its edges ab, ac and its shape (sliver or not). Queries then need two
// dot products instead of six, and no area test.
struct TriangleRecord {
  Vec3 v[3];                  // a, b, c
  double d00, d01, d11;       // ab.ab, ab.ac, ac.ac
  double inv_area2;           // 1 / (d00 d11 - d01^2); 0 for a sliver
};

inline TriangleRecord make_triangle_record(const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
  TriangleRecord t{{a, b, c}, 0, 0, 0, 0};
  const Vec3 ab = b - a, ac = c - a;
  t.d00 = ab.squaredNorm();
  t.d01 = ab.dot(ac);
  t.d11 = ac.squaredNorm();
  // Shape against the two longest edges: sin^2 of the smallest angle.
  const double bc2 = (c - b).squaredNorm();
  const double area2 = t.d00 * t.d11 - t.d01 * t.d01;
  const double lmax = std::max({t.d00, t.d11, bc2});
  const double lmid = t.d00 + t.d11 + bc2 - lmax - std::min({t.d00, t.d11, bc2});
  t.inv_area2 = area2 > kSliverSin2 * lmax * lmid ? 1 / area2 : 0;
  return t;
}

inline PointTriangleResult closest_on_triangle(const Vec3& p, const TriangleRecord& t) noexcept {
  const Vec3& a = t.v[0];
  const Vec3& b = t.v[1];
  const Vec3& c = t.v[2];
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return detail::vertex_result(p, a, 0);
  // With bp = ap - ab and cp = ap - ac, the other four dot products follow
  // from the Gram matrix.
  const double d3 = d1 - t.d00, d4 = d2 - t.d01;
  if (d3 >= 0 && d4 <= d3) return detail::vertex_result(p, b, 1);
  if (t.inv_area2 == 0) return detail::sliver_closest(p, a, b, c);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return detail::edge_result(p, a, b, d1 / (d1 - d3), 0);
  const double d5 = d1 - t.d01, d6 = d2 - t.d11;
  if (d6 >= 0 && d5 <= d6) return detail::vertex_result(p, c, 2);
  const double vb = d5 * d2 - d1 * d6;
  // Edge 2 runs from c to a: parameter 1 - w.
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return detail::edge_result(p, c, a, 1 - d2 / (d2 - d6), 2);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return detail::edge_result(p, b, c, (d4 - d3) / ((d4 - d3) + (d5 - d6)), 1);
  }
  PointTriangleResult r;
  const double v = vb * t.inv_area2, w = vc * t.inv_area2;
  r.bary[0] = 1 - v - w;
  r.bary[1] = v;
  r.bary[2] = w;
  r.point = a + v * ab + w * ac;
  r.dist2 = (p - r.point).squaredNorm();
  r.feature = Feature::kFace;
  r.index = 0;
  return r;
}

inline PointTriangleResult closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                               const Vec3& c) noexcept {
  return closest_on_triangle(p, make_triangle_record(a, b, c));
}

}  // namespace vfix::geometry
