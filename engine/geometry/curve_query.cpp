// The haptic-thread side of a Curve: evaluation and closest point. Nothing
// here allocates, locks or throws; the only memory is the fixed stack of the
// tree descent.
#include <algorithm>
#include <cmath>

#include "geometry/curve.hpp"

namespace vfix::geometry {
namespace {

// Relative slack on a computed centre distance, above the rounding of a
// 3-vector norm, so a node is pruned only when it surely cannot hold a
// closer point.
constexpr double kNormSlack = 1e-14;
// How far the coherent seed walks along the curve before the tree takes over.
constexpr int kWalkSegments = 32;

}  // namespace

uint32_t Curve::segment_at(double s) const noexcept {
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const auto k = static_cast<std::ptrdiff_t>(it - s_.begin()) - 1;
  return static_cast<uint32_t>(std::clamp<std::ptrdiff_t>(k, 0, static_cast<std::ptrdiff_t>(segment_count()) - 1));
}

Vec3 Curve::point(double s) const noexcept {
  if (empty() || std::isnan(s)) return Vec3::Zero();
  s = std::clamp(s, 0.0, length());
  const uint32_t k = segment_at(s);
  const double ds = s_[k + 1] - s_[k];
  const double t = ds > 0 ? std::clamp((s - s_[k]) / ds, 0.0, 1.0) : 0.0;
  return t >= 1.0 ? vertices_[k + 1] : Vec3(vertices_[k] + t * (vertices_[k + 1] - vertices_[k]));
}

Vec3 Curve::tangent(double s) const noexcept {
  if (empty() || std::isnan(s)) return Vec3::Zero();
  s = std::clamp(s, 0.0, length());
  CurveClosest c;
  c.segment = segment_at(s);
  const double ds = s_[c.segment + 1] - s_[c.segment];
  c.t = ds > 0 ? std::clamp((s - s_[c.segment]) / ds, 0.0, 1.0) : 0.0;
  complete(c);
  return c.tangent;
}

double Curve::fit_parameter(double s) const noexcept {
  if (u_.empty() || std::isnan(s)) return 0.0;
  s = std::clamp(s, 0.0, length());
  const uint32_t k = segment_at(s);
  const double ds = s_[k + 1] - s_[k];
  const double t = ds > 0 ? std::clamp((s - s_[k]) / ds, 0.0, 1.0) : 0.0;
  return u_[k] + t * (u_[k + 1] - u_[k]);
}

// In scalars rather than Eigen expressions: this and the node bound are the
// whole inner loop, and unoptimised (sanitizer) builds run Eigen's templates
// an order of magnitude slower. The arithmetic is the same either way.
void Curve::test_segment(const Vec3& p, uint32_t k, CurveClosest& best) const noexcept {
  const double* a = vertices_[k].data();
  const double* b = vertices_[k + 1].data();
  const double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double ap = (p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1] + (p[2] - a[2]) * d[2];
  const double t = dd > 0 ? std::clamp(ap / dd, 0.0, 1.0) : 0.0;
  double q[3];
  for (int c = 0; c < 3; ++c) q[c] = t >= 1.0 ? b[c] : a[c] + t * d[c];
  const double e[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
  const double dist = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  if (dist < best.distance) {
    best.distance = dist;
    best.point = Vec3(q[0], q[1], q[2]);
    best.segment = k;
    best.t = t;
  }
}

void Curve::complete(CurveClosest& c) const noexcept {
  const uint32_t k = c.segment;
  c.s = c.t >= 1.0 ? s_[k + 1] : s_[k] + c.t * (s_[k + 1] - s_[k]);
  c.u = u_.empty() ? c.s : c.t >= 1.0 ? u_[k + 1] : u_[k] + c.t * (u_[k + 1] - u_[k]);
  Vec3 tan = (1.0 - c.t) * tangents_[k] + c.t * tangents_[k + 1];
  double n = tan.norm();
  if (!(n > 1e-12)) {  // vertex tangents opposed: the segment itself decides
    tan = vertices_[k + 1] - vertices_[k];
    n = tan.norm();
  }
  c.tangent = n > 0 ? Vec3(tan / n) : tangents_[k];
}

void Curve::descend(const Vec3& p, CurveClosest& best, uint64_t& nodes, uint64_t& segments) const noexcept {
  struct Entry {
    uint32_t node;
    double lower_bound;
  };
  // Each level pushes at most two entries and pops one before descending.
  Entry stack[2 * kMaxDepth + 2];
  int top = 0;
  auto bound = [&](const Node& n) {
    const double* c = n.center.data();
    const double e[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    return std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) * (1.0 - kNormSlack) - n.radius;
  };
  stack[top++] = Entry{0, bound(nodes_[0])};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.lower_bound >= best.distance) continue;
    ++nodes;
    const Node& n = nodes_[e.node];
    if (n.left == UINT32_MAX) {
      for (uint32_t k = n.first; k < n.last; ++k) test_segment(p, k, best);
      segments += n.last - n.first;
      continue;
    }
    const double bl = bound(nodes_[n.left]);
    const double br = bound(nodes_[n.right]);
    // The nearer child goes on top, so it is searched first and tightens
    // the bound the farther one must beat.
    const bool left_first = bl <= br;
    const Entry near{left_first ? n.left : n.right, left_first ? bl : br};
    const Entry far{left_first ? n.right : n.left, left_first ? br : bl};
    if (far.lower_bound < best.distance) stack[top++] = far;
    if (near.lower_bound < best.distance) stack[top++] = near;
  }
}

CurveClosest Curve::closest(const Vec3& p) const noexcept {
  CurveClosest best;
  if (empty() || !p.allFinite()) return best;
  uint64_t nodes = 0, segments = 0;
  descend(p, best, nodes, segments);
  if (best.valid()) complete(best);
  return best;
}

CurveClosest Curve::closest(const Vec3& p, CurveQueryState& state) const noexcept {
  CurveClosest best;
  if (empty() || !p.allFinite()) return best;  // the state keeps the last good answer
  ++state.calls;
  const auto nseg = static_cast<uint32_t>(segment_count());
  if (state.primed && state.last_segment < nseg) {
    // Seed: the previous segment, then downhill along the curve either way.
    // A small motion is usually answered here and the tree only certifies.
    const uint32_t k = state.last_segment;
    test_segment(p, k, best);
    uint64_t walked = 1;
    for (uint32_t j = k + 1; j < nseg && j <= k + kWalkSegments; ++j, ++walked) {
      test_segment(p, j, best);
      if (best.segment != j) break;
    }
    for (uint32_t j = k; j > 0 && j + kWalkSegments >= k; --j, ++walked) {
      test_segment(p, j - 1, best);
      if (best.segment != j - 1) break;
    }
    state.segments += walked;
  }
  descend(p, best, state.nodes, state.segments);
  if (!best.valid()) return best;
  complete(best);
  state.last_segment = best.segment;
  state.primed = true;
  return best;
}

CurveClosest Curve::closest_brute_force(const Vec3& p) const noexcept {
  CurveClosest best;
  if (empty() || !p.allFinite()) return best;
  for (uint32_t k = 0; k + 1 < vertices_.size(); ++k) test_segment(p, k, best);
  if (best.valid()) complete(best);
  return best;
}

CurveClosest Curve::refine_on_fit(const Vec3& p, const CurveClosest& near) const noexcept {
  if (!fit_ || !near.valid() || !p.allFinite() || near.segment >= segment_count()) return near;
  const ParametricCurve& f = *fit_;
  const uint32_t k = near.segment;
  // The fit's closest point lies within a segment of the polyline's (the
  // polyline is within tolerance of the fit): search the neighbours too.
  const uint32_t k_lo = k > 0 ? k - 1 : k;
  const uint32_t k_hi = std::min<uint32_t>(k + 2, static_cast<uint32_t>(segment_count()));
  const double lo = u_[k_lo], hi = u_[k_hi];
  double u = u_[k] + near.t * (u_[k + 1] - u_[k]);
  Vec3 c = f.point(u);
  double d2 = (c - p).squaredNorm();
  // Newton on g(u) = (c(u) - p) . c'(u). A step is taken when it lowers the
  // distance, or when the distance is flat to rounding (near the minimum
  // it changes only at second order) and |g| falls.
  double g = (c - p).dot(f.derivative(u));
  for (int it = 0; it < 16 && g != 0; ++it) {
    const Vec3 d1 = f.derivative(u);
    const Vec3 r = c - p;
    double h = d1.squaredNorm() + r.dot(f.second_derivative(u));
    if (!(h > 0)) h = d1.squaredNorm();  // not convex here: a Gauss-Newton step
    if (!(h > 0)) break;
    double step = -g / h;
    bool moved = false, converged = false;
    for (int halve = 0; halve < 8; ++halve, step *= 0.5) {
      const double un = std::clamp(u + step, lo, hi);
      if (un == u) break;
      const Vec3 cn = f.point(un);
      const double dn = (cn - p).squaredNorm();
      const double gn = (cn - p).dot(f.derivative(un));
      if (dn < d2 || (dn <= d2 * (1 + 1e-13) && std::abs(gn) < std::abs(g))) {
        moved = true;
        converged = std::abs(un - u) <= 1e-12 * (hi - lo);  // quadratic: the next step is below rounding
        u = un;
        c = cn;
        d2 = std::min(d2, dn);
        g = gn;
        break;
      }
    }
    if (!moved || converged) break;
  }
  CurveClosest out;
  out.point = c;
  out.distance = std::sqrt(d2);
  uint32_t j = k_lo;
  while (j + 1 < k_hi && u > u_[j + 1]) ++j;
  out.segment = j;
  const double du = u_[j + 1] - u_[j];
  out.t = du > 0 ? std::clamp((u - u_[j]) / du, 0.0, 1.0) : 0.0;
  out.s = s_[j] + arc_length(f, u_[j], std::clamp(u, u_[j], u_[j + 1]));
  out.u = u;
  const Vec3 d1 = f.derivative(u);
  const double n = d1.norm();
  out.tangent = n > 0 ? Vec3(d1 / n) : near.tangent;
  return out;
}

}  // namespace vfix::geometry
