// The curve the engine queries: a dense polyline parametrised by arc length
// s (m), built from an exact fit (kept behind it for refinement) or given as
// a polyline, plus a bounding-sphere tree over runs of its segments.
//
// Closest point is exact to the polyline. The fit-built polyline stays
// within CurveOptions::tolerance of the fit (1 um by default), and
// refine_on_fit() lands on the fit itself.
//
// Threads: a Curve is immutable after construction; every const noexcept
// member is [thread-safe, real-time safe]: no allocation, lock or throw,
// time bounded by the segment count. A coherent query's CurveQueryState
// belongs to one caller (the haptic thread keeps one across ticks).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "geometry/curve_parametric.hpp"
#include "geometry/mesh.hpp"

namespace vfix::geometry {

struct CurveOptions {
  double tolerance = 1e-6;    // m, greatest distance of the polyline from the fit
  double max_segment = 1e-3;  // m, longest segment, so s interpolates finely
  std::size_t max_vertices = std::size_t{1} << 20;
};

struct CurveClosest {
  Vec3 point = Vec3::Zero();  // m, on the curve
  double distance = std::numeric_limits<double>::infinity();  // m
  double s = 0;                // m, arc length of `point` from the start
  Vec3 tangent = Vec3::Zero(); // unit, towards increasing s
  double u = 0;                // the fit's own parameter at `point` (s for a polyline curve)
  uint32_t segment = UINT32_MAX;
  double t = 0;                // position within the segment, [0, 1]
  bool valid() const noexcept { return segment != UINT32_MAX; }
};

// What a coherent query remembers between calls.
struct CurveQueryState {
  uint32_t last_segment = 0;
  bool primed = false;
  // Diagnostics: calls, and the work they did (tree nodes and segments tested).
  uint64_t calls = 0, nodes = 0, segments = 0;
};

class Curve {
 public:
  Curve() = default;  // empty: every query is invalid

  // [main/modeler] Samples the fit adaptively until each segment is within
  // tolerance of it. Throws std::invalid_argument on bad options and
  // std::length_error when that needs more than max_vertices.
  static Curve from_fit(std::shared_ptr<const ParametricCurve> fit, const CurveOptions& options = {});
  // [main/modeler] A polyline as given (consecutive duplicates dropped);
  // s is the chord length. Throws std::invalid_argument for fewer than two
  // distinct points or a non-finite one.
  static Curve from_polyline(std::span<const Vec3> points);

  bool empty() const noexcept { return vertices_.size() < 2; }
  double length() const noexcept { return empty() ? 0.0 : s_.back(); }
  std::size_t segment_count() const noexcept { return empty() ? 0 : vertices_.size() - 1; }
  const std::vector<Vec3>& vertices() const noexcept { return vertices_; }
  const std::vector<double>& arc_lengths() const noexcept { return s_; }  // s at each vertex
  // The measured greatest polyline-to-fit distance (0 for a polyline curve).
  double deviation() const noexcept { return deviation_; }

  // Evaluation at arc length s (clamped to [0, length()]); O(log n).
  Vec3 point(double s) const noexcept;
  Vec3 tangent(double s) const noexcept;  // unit, d point / ds
  // Points every `spacing` (or a little less) in s, both ends included.
  std::vector<Vec3> sample(double spacing) const;

  // The exact fit behind the polyline (null for a polyline curve), and the
  // fit parameter at arc length s (interpolated between vertices).
  const ParametricCurve* fit() const noexcept { return fit_.get(); }
  double fit_parameter(double s) const noexcept;

  // Global closest point: best-first descent of the sphere tree.
  CurveClosest closest(const Vec3& p) const noexcept;
  // Coherent: starts from the previous answer's segment, walks downhill
  // along the curve, then lets the tree certify that nothing farther is
  // closer. The answer is the global one, whatever the jump.
  CurveClosest closest(const Vec3& p, CurveQueryState& state) const noexcept;
  // Every segment, in order: the reference the tests hold the others to.
  CurveClosest closest_brute_force(const Vec3& p) const noexcept;
  // Newton on the fit from a polyline answer: the closest point on the fit
  // itself near `near` (returns `near` for a polyline curve).
  CurveClosest refine_on_fit(const Vec3& p, const CurveClosest& near) const noexcept;

 private:
  struct Node {
    Vec3 center;
    double radius;            // m, conservatively inflated
    uint32_t first, last;     // segments [first, last)
    uint32_t left, right;     // children; UINT32_MAX for a leaf
  };
  static constexpr uint32_t kLeafSegments = 8;
  static constexpr int kMaxDepth = 48;

  void finish();  // tangents checked, tree built
  uint32_t build_node(uint32_t first, uint32_t last, int depth);
  uint32_t segment_at(double s) const noexcept;
  void test_segment(const Vec3& p, uint32_t k, CurveClosest& best) const noexcept;
  void complete(CurveClosest& c) const noexcept;  // s and tangent from segment and t
  void descend(const Vec3& p, CurveClosest& best, uint64_t& nodes, uint64_t& segments) const noexcept;

  std::vector<Vec3> vertices_;
  std::vector<double> s_;      // arc length at each vertex
  std::vector<Vec3> tangents_; // unit tangent at each vertex
  std::vector<double> u_;      // fit parameter at each vertex (empty without a fit)
  std::vector<Node> nodes_;    // nodes_[0] is the root
  std::shared_ptr<const ParametricCurve> fit_;
  double deviation_ = 0;
};

}  // namespace vfix::geometry
