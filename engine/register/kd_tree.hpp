// A static 3-d tree for the truncated E-step: which moved points lie within
// the kernel cutoff of an x_n. Built once per iteration (the moved set
// changes), queried N times. Written here because the engine's spatial
// structures are over triangles (Embree, CGAL's AABB tree) and the range
// query with squared distances is twenty lines.
// Threads: construction [modeler]; const queries [any], concurrently.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "register/cpd_transform.hpp"

namespace vfix::reg {

struct Neighbour {
  int32_t index;  // row in the set the tree was built on
  double d2;      // squared distance
};

class KdTree {
 public:
  explicit KdTree(const Points& points, int leaf_size = 8);

  // Appends every point with |p - q|^2 <= r2 (order unspecified). With
  // tree_positions, Neighbour::index is the point's position in the tree's
  // order (row_of maps it back): a leaf's points are consecutive, so
  // per-point accumulators kept in that order are written contiguously.
  void radius(const Vec3& q, double r2, std::vector<Neighbour>& out, bool tree_positions = false) const;
  // The position ranges [begin, end) of the leaves whose box meets the ball,
  // and the points in tree order (x, y, z interleaved): for a caller that
  // takes every point of those leaves as candidates.
  void leaves(const Vec3& q, double r2, std::vector<std::pair<int32_t, int32_t>>& out) const;
  const double* tree_xyz() const noexcept { return xyz_.data(); }
  int32_t row_of(int32_t position) const noexcept { return order_[static_cast<size_t>(position)]; }
  int32_t size() const noexcept { return static_cast<int32_t>(order_.size()); }
  // The closest point (the tree is never empty).
  Neighbour nearest(const Vec3& q) const;

 private:
  struct Node {
    double lo[3], hi[3];
    int32_t begin, end;    // range in order_/xyz_
    int32_t left, right;   // children; -1 for a leaf
  };
  int32_t build(int32_t begin, int32_t end, int leaf_size);
  static double box_d2(const Node& n, const Vec3& q) noexcept;

  std::vector<Node> nodes_;
  std::vector<int32_t> order_;  // tree order -> original row
  std::vector<double> xyz_;     // points in tree order, interleaved
};

}  // namespace vfix::reg
