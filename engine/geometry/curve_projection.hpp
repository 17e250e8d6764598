// A curve carried onto a mesh: each sample to its closest surface point.
// The result is the polyline through the projected samples, not a refit: a
// refit would leave the surface again between (and at) the samples, and the
// curve-following fixture wants its curve on the surface it renders.
//
// [main/modeler] only; the mesh is reached through ClosestPointQuery, so any
// backend (brute force, CGAL, Embree) serves.
#pragma once

#include <span>
#include <vector>

#include "geometry/closest_point.hpp"
#include "geometry/curve.hpp"

namespace vfix::geometry {

struct CurveProjectionOptions {
  // m between samples along the source curve. It bounds how far the
  // polyline can cut a corner of the surface between two samples.
  double spacing = 0.25e-3;
};

struct ProjectedCurve {
  Curve curve;              // through `points`, s = chord length
  std::vector<Vec3> points; // on the mesh (consecutive duplicates dropped)
  double max_offset = 0;    // m, the largest distance a sample moved
  double rms_offset = 0;    // m
};

// Each point to its closest mesh point. Throws std::runtime_error when the
// query has no answer (an empty mesh, a non-finite point).
std::vector<Vec3> project_points_onto_mesh(std::span<const Vec3> points, const ClosestPointQuery& mesh);

// Samples `curve` every options.spacing in s (both ends kept), projects
// them, and joins them into a new curve. Throws std::invalid_argument for
// an empty curve or a bad spacing, std::runtime_error as above, and when
// every sample lands on one point.
ProjectedCurve project_curve_onto_mesh(const Curve& curve, const ClosestPointQuery& mesh,
                                       const CurveProjectionOptions& options = {});

}  // namespace vfix::geometry
