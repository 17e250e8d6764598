#include "geometry/curve_projection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vfix::geometry {

std::vector<Vec3> project_points_onto_mesh(std::span<const Vec3> points, const ClosestPointQuery& mesh) {
  std::vector<Vec3> out;
  out.reserve(points.size());
  QueryState state;  // successive samples are close: let a coherent backend use it
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ClosestPoint c = mesh.closest(points[i], state);
    if (!c.valid()) {
      throw std::runtime_error(std::string("project onto mesh (") + mesh.name() + "): no closest point for sample " +
                               std::to_string(i) + (points[i].allFinite() ? " (empty mesh?)" : " (not finite)"));
    }
    out.push_back(c.point);
  }
  return out;
}

ProjectedCurve project_curve_onto_mesh(const Curve& curve, const ClosestPointQuery& mesh,
                                       const CurveProjectionOptions& options) {
  if (curve.empty()) throw std::invalid_argument("project_curve_onto_mesh: the curve is empty");
  const std::vector<Vec3> samples = curve.sample(options.spacing);  // checks the spacing
  const std::vector<Vec3> on_mesh = project_points_onto_mesh(samples, mesh);

  ProjectedCurve out;
  double sum = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double d = (on_mesh[i] - samples[i]).norm();
    sum += d * d;
    out.max_offset = std::max(out.max_offset, d);
    // Samples that land on one mesh point (a vertex or an edge under a
    // concave stretch) would make zero-length segments.
    if (out.points.empty() || (on_mesh[i] - out.points.back()).squaredNorm() > 0) out.points.push_back(on_mesh[i]);
  }
  out.rms_offset = std::sqrt(sum / static_cast<double>(samples.size()));
  if (out.points.size() < 2) {
    throw std::runtime_error("project_curve_onto_mesh: every sample projects to the same mesh point");
  }
  out.curve = Curve::from_polyline(out.points);
  return out;
}

}  // namespace vfix::geometry
