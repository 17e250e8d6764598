// Construction of a Curve: adaptive sampling of a fit, or a given polyline;
// then vertex tangents and the sphere tree the queries certify with.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "geometry/curve.hpp"

namespace vfix::geometry {
namespace {

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

// Sampling state: emits vertices in order while bisecting intervals whose
// chord strays from the fit by more than the tolerance. The sag is tested
// at the quarter points, not just the middle, so an inflection that leaves
// the midpoint on the chord is still seen.
struct Sampler {
  const ParametricCurve& fit;
  const CurveOptions& options;
  std::vector<Vec3>& vertices;
  std::vector<double>& u;
  double deviation = 0;

  void refine(double a, const Vec3& pa, double b, const Vec3& pb, int depth) {
    const double m = 0.5 * (a + b);
    const Vec3 pm = fit.point(m);
    const double dev = std::max({distance_to_segment(pm, pa, pb),
                                 distance_to_segment(fit.point(0.5 * (a + m)), pa, pb),
                                 distance_to_segment(fit.point(0.5 * (m + b)), pa, pb)});
    const bool fine = dev <= options.tolerance && (pb - pa).norm() <= options.max_segment;
    // Depth 60 halves a unit interval below double resolution: a fit that
    // still fails there is not smooth (or not finite) and is taken as is.
    if (fine || depth >= 60 || !(m > a && m < b)) {
      deviation = std::max(deviation, dev);
      vertices.push_back(pb);
      u.push_back(b);
      if (vertices.size() > options.max_vertices) {
        throw std::length_error("Curve::from_fit: more than " + std::to_string(options.max_vertices) +
                                " vertices needed for a tolerance of " +
                                std::to_string(options.tolerance) + " m");
      }
      return;
    }
    refine(a, pa, m, pm, depth + 1);
    refine(m, pm, b, pb, depth + 1);
  }
};

}  // namespace

Curve Curve::from_fit(std::shared_ptr<const ParametricCurve> fit, const CurveOptions& options) {
  if (!fit) throw std::invalid_argument("Curve::from_fit: no fit");
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance) || !(options.max_segment > 0) ||
      !std::isfinite(options.max_segment) || options.max_vertices < 2) {
    throw std::invalid_argument("Curve::from_fit: tolerance and max_segment must be positive and finite, "
                                "max_vertices at least 2");
  }
  const double ub = fit->u_begin(), ue = fit->u_end();
  if (!(ue > ub) || !std::isfinite(ub) || !std::isfinite(ue)) {
    throw std::invalid_argument("Curve::from_fit: the fit's parameter range is empty");
  }
  std::vector<double> breaks = fit->breaks();
  breaks.push_back(ub);
  breaks.push_back(ue);
  for (double& b : breaks) b = std::clamp(b, ub, ue);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

  Curve c;
  c.fit_ = std::move(fit);
  Sampler sampler{*c.fit_, options, c.vertices_, c.u_};
  c.vertices_.push_back(c.fit_->point(ub));
  c.u_.push_back(ub);
  // A single polynomial piece (a Bernstein curve) may turn a lot; a start
  // of several pieces keeps the sag test from being fooled at the top level.
  const int pieces = breaks.size() == 2 ? 32 : 2;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    for (int j = 0; j < pieces; ++j) {
      const double a = j == 0 ? breaks[i] : breaks[i] + (breaks[i + 1] - breaks[i]) * j / pieces;
      const double b = j + 1 == pieces ? breaks[i + 1] : breaks[i] + (breaks[i + 1] - breaks[i]) * (j + 1) / pieces;
      if (!(b > a)) continue;
      const Vec3 pb = c.fit_->point(b);
      sampler.refine(a, c.vertices_.back(), b, pb, 0);
    }
  }
  c.deviation_ = sampler.deviation;
  for (const Vec3& v : c.vertices_) {
    if (!v.allFinite()) throw std::invalid_argument("Curve::from_fit: the fit is not finite");
  }

  c.s_.assign(c.vertices_.size(), 0.0);
  for (std::size_t k = 1; k < c.vertices_.size(); ++k) {
    c.s_[k] = c.s_[k - 1] + arc_length(*c.fit_, c.u_[k - 1], c.u_[k]);
  }
  c.tangents_.resize(c.vertices_.size());
  for (std::size_t k = 0; k < c.vertices_.size(); ++k) c.tangents_[k] = c.fit_->derivative(c.u_[k]);
  c.finish();
  return c;
}

Curve Curve::from_polyline(std::span<const Vec3> points) {
  Curve c;
  for (const Vec3& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("Curve::from_polyline: a point is not finite");
    if (c.vertices_.empty() || (p - c.vertices_.back()).squaredNorm() > 0) c.vertices_.push_back(p);
  }
  if (c.vertices_.size() < 2) {
    throw std::invalid_argument("Curve::from_polyline: needs at least two distinct points, found " +
                                std::to_string(c.vertices_.size()));
  }
  const std::size_t n = c.vertices_.size();
  c.s_.assign(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) c.s_[k] = c.s_[k - 1] + (c.vertices_[k] - c.vertices_[k - 1]).norm();
  // A vertex's tangent bisects its two segments, so that the interpolated
  // tangent turns smoothly instead of jumping at every vertex.
  c.tangents_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 in = k > 0 ? (c.vertices_[k] - c.vertices_[k - 1]).normalized() : Vec3::Zero();
    const Vec3 out = k + 1 < n ? (c.vertices_[k + 1] - c.vertices_[k]).normalized() : Vec3::Zero();
    c.tangents_[k] = in + out;
  }
  c.finish();
  return c;
}

void Curve::finish() {
  const std::size_t n = vertices_.size();
  for (std::size_t k = 0; k < n; ++k) {
    Vec3& t = tangents_[k];
    const double norm = t.norm();
    if (norm > 1e-300 && std::isfinite(norm)) {
      t /= norm;
    } else {
      // A stationary point of the fit, or a polyline turning back on itself:
      // the adjacent segment gives the only meaningful direction.
      const std::size_t a = k + 1 < n ? k : k - 1;
      t = (vertices_[a + 1] - vertices_[a]).normalized();
    }
  }
  const std::size_t segments = n - 1;
  if (segments >= UINT32_MAX) throw std::length_error("Curve: too many segments");
  nodes_.clear();
  nodes_.reserve(2 * (segments / kLeafSegments + 1));
  build_node(0, static_cast<uint32_t>(segments), 0);
}

uint32_t Curve::build_node(uint32_t first, uint32_t last, int depth) {
  if (depth >= kMaxDepth) throw std::length_error("Curve: sphere tree too deep");
  const auto index = static_cast<uint32_t>(nodes_.size());
  nodes_.push_back(Node{Vec3::Zero(), 0, first, last, UINT32_MAX, UINT32_MAX});
  // Segments lie in the convex hull of their end points, so a sphere around
  // the vertices holds the segments.
  Vec3 lo = vertices_[first], hi = vertices_[first];
  for (uint32_t k = first + 1; k <= last; ++k) {
    lo = lo.cwiseMin(vertices_[k]);
    hi = hi.cwiseMax(vertices_[k]);
  }
  const Vec3 center = 0.5 * (lo + hi);
  double r = 0;
  for (uint32_t k = first; k <= last; ++k) r = std::max(r, (vertices_[k] - center).norm());
  // Inflated past the rounding of the norm above, so the lower bound a query
  // computes from it never exceeds the true one.
  nodes_[index].center = center;
  nodes_[index].radius = r * (1 + 1e-12) + 1e-15;
  if (last - first > kLeafSegments) {
    const uint32_t mid = first + (last - first) / 2;
    const uint32_t left = build_node(first, mid, depth + 1);
    const uint32_t right = build_node(mid, last, depth + 1);
    nodes_[index].left = left;
    nodes_[index].right = right;
  }
  return index;
}

std::vector<Vec3> Curve::sample(double spacing) const {
  if (!(spacing > 0) || !std::isfinite(spacing)) {
    throw std::invalid_argument("Curve::sample: spacing must be positive and finite");
  }
  if (empty()) return {};
  const double n_real = std::ceil(length() / spacing);
  if (n_real > 1e8) throw std::length_error("Curve::sample: more than 1e8 samples");
  const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(n_real));
  std::vector<Vec3> out;
  out.reserve(n + 1);
  for (std::size_t i = 0; i <= n; ++i) out.push_back(point(length() * static_cast<double>(i) / static_cast<double>(n)));
  return out;
}

}  // namespace vfix::geometry
