#include "geometry/query_workloads.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace vfix::geometry {

namespace {

// Triangle picker by area: cumulative areas and a binary search.
class AreaSampler {
 public:
  explicit AreaSampler(const ClosestMesh& m) : m_(m) {
    cum_.reserve(m.triangle_count());
    double s = 0;
    for (uint32_t t = 0; t < m.triangle_count(); ++t) {
      const auto& c = m.corners(t);
      s += 0.5 * (c.v[1] - c.v[0]).cross(c.v[2] - c.v[0]).norm();
      cum_.push_back(s);
    }
  }
  // A uniformly random point of the surface and its triangle.
  std::pair<Vec3, uint32_t> sample(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(0, 1);
    const double x = u(rng) * cum_.back();
    const auto t = static_cast<uint32_t>(std::min<size_t>(
        std::upper_bound(cum_.begin(), cum_.end(), x) - cum_.begin(), cum_.size() - 1));
    double a = u(rng), b = u(rng);
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    const auto& c = m_.corners(t);
    return {c.v[0] + a * (c.v[1] - c.v[0]) + b * (c.v[2] - c.v[0]), t};
  }

 private:
  const ClosestMesh& m_;
  std::vector<double> cum_;
};

Vec3 near_point(const ClosestMesh& m, const AreaSampler& s, std::mt19937_64& rng, double max_offset) {
  std::uniform_real_distribution<double> off(-max_offset, max_offset);
  const auto [x, t] = s.sample(rng);
  return x + off(rng) * m.normals().face[t];
}

}  // namespace

std::vector<Vec3> random_points_near_surface(const ClosestMesh& mesh, size_t count, double max_offset,
                                             uint64_t seed) {
  std::vector<Vec3> out;
  if (mesh.empty()) return out;
  std::mt19937_64 rng(seed);
  const AreaSampler sampler(mesh);
  out.reserve(count);
  for (size_t i = 0; i < count; ++i) out.push_back(near_point(mesh, sampler, rng, max_offset));
  return out;
}

std::vector<Vec3> surface_trajectory(const ClosestMesh& mesh, const ClosestPointQuery& query,
                                     const TrajectorySpec& spec) {
  std::vector<Vec3> out;
  if (mesh.empty()) return out;
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> turn(0, spec.turn_rate);
  std::uniform_real_distribution<double> jitter(-1e-6, 1e-6);
  const AreaSampler sampler(mesh);
  auto [c, t0] = sampler.sample(rng);
  Vec3 n = mesh.normals().face[t0];
  // Any unit vector in the tangent plane to start with.
  Vec3 heading = n.unitOrthogonal();
  out.reserve(spec.count);
  for (size_t k = 0; k < spec.count; ++k) {
    if (spec.jump_every > 0 && k > 0 && k % spec.jump_every == 0) {
      out.push_back(near_point(mesh, sampler, rng, spec.jump_max_offset));
      continue;
    }
    const double phase = 2 * std::numbers::pi * static_cast<double>(k) / spec.height_period;
    const double h = spec.height_mean + spec.height_amplitude * std::sin(phase);
    // Turn the heading about the normal, step, re-project onto the surface.
    heading = Eigen::AngleAxisd(turn(rng), n) * heading;
    const ClosestPoint cp = query.closest(c + spec.step * heading);
    if (!cp.valid()) break;
    c = cp.point;
    n = cp.normal;
    heading = (heading - heading.dot(n) * n);
    if (heading.squaredNorm() < 1e-12) heading = n.unitOrthogonal();
    heading.normalize();
    // A point lifted from an edge or vertex along its pseudonormal lies on
    // the medial axis (equidistant from the faces there), where the nearest
    // point is not unique; a random sub-micrometre sideways nudge makes such
    // queries as rare as they are in use.
    out.push_back(c + h * n + jitter(rng) * heading + jitter(rng) * n.cross(heading));
  }
  return out;
}

}  // namespace vfix::geometry
