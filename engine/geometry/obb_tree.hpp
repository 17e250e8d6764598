// vfix's tree for exact closest-point queries near a surface: a binary
// bounding-volume hierarchy of oriented boxes (OBBs), each aligned with the
// principal axes of its triangles' vertices.
//
// Why not axis-aligned boxes: a query d away from the surface must visit
// every box within d. An axis-aligned box of a tilted surface patch of size
// L is ~L thick along the normal, so boxes up to sqrt(2 d L) sideways reach
// into the query's ball: at 1M triangles (L ~ 0.3 mm per leaf) and d = 3 mm,
// Embree tests ~110 triangles per query even with the exact answer as its
// radius. The box aligned with the patch is as thin as the patch's
// curvature (L^2 / 8R), so only boxes whose footprint holds the query's
// foot survive: a few per level.
//
// Layout: the two children of a node are stored side by side in one
// NodePair (structure of arrays), so one pass of two-lane arithmetic tests
// both, and a coherent query's climb finds each sibling in the pair it is
// already reading.
//
// Exact: boxes are fitted and tested in double, and the pruning test
// allows 1e-14 (M + |p|) of rounding (M = max |vertex coordinate|), orders
// above the error of the dot products involved; the exact point-triangle
// routine decides among the survivors.
// [main/modeler] to build; queries [thread-safe, real-time safe]: a
// fixed-size stack, no allocation, no lock, no throw.
#pragma once

#include <memory>
#include <vector>

#include "geometry/closest_mesh.hpp"

namespace vfix::geometry {

class ObbTree {
 public:
  static constexpr uint32_t kLeafSize = 4;

  // [main/modeler]
  explicit ObbTree(std::shared_ptr<const ClosestMesh> mesh);

  const ClosestMesh& mesh() const noexcept { return *mesh_; }
  size_t node_count() const noexcept { return 2 * pairs_.size() + 1; }
  uint32_t depth() const noexcept { return depth_; }

  // [thread-safe, real-time safe] Improves (best_t, best) to the nearest
  // triangle to p among those within min(radius, current best) of p.
  // best_t == UINT32_MAX with best.dist2 = +inf means "nothing yet".
  // Returns the number of triangles tested.
  uint32_t nearest(const Vec3& p, double radius, uint32_t& best_t, PointTriangleResult& best) const noexcept;

  // [thread-safe, real-time safe] The same search, for a best_t that is
  // already a good candidate (a coherent query's walk result): bottom-up
  // from best_t's leaf, searching each sibling subtree on the way to the
  // root. Every triangle is in that leaf or below one of those siblings, so
  // nothing is missed; and the climb tests one box per level where a
  // descent from the root tests two.
  uint32_t search_from(const Vec3& p, uint32_t& best_t, PointTriangleResult& best) const noexcept;

  // [thread-safe, real-time safe] ClosestMesh::test from the tree's own
  // leaf-ordered copy: a walk next to the tree's search reads the same
  // cache lines instead of a second copy of the triangles.
  PointTriangleResult test(uint32_t t, const Vec3& p) const noexcept {
    return closest_on_triangle(p, leaf_corners_[slot_of_[t]]);
  }

 private:
  // Box k-th axis a_k: the box is |x . a_k - c_k| <= h_k for k = 0, 1, 2.
  struct Box {
    Vec3 axis[3];
    double c[3], h[3];
  };
  // A node's two children, lane 0 and lane 1.
  struct alignas(64) NodePair {
    double ax[3][2], ay[3][2], az[3][2];  // axis k of lane j: (ax[k][j], ay[k][j], az[k][j])
    double c[3][2], h[3][2];
    uint32_t first[2];   // leaf: first slot in the leaf arrays; inner: its children's pair
    uint32_t count[2];   // leaf: triangles (> 0); inner: 0
    uint32_t parent;     // pair holding this pair's parent node (UINT32_MAX: the root's children)
    uint8_t parent_lane;
  };
  struct Query;

  void bounds(const NodePair& n, const Vec3& p, double b2[2]) const noexcept;
  void test_leaf(uint32_t first, uint32_t count, Query& q) const noexcept;
  void descend(uint32_t first, uint32_t count, double b2, Query& q) const noexcept;
  Box fit(const uint32_t* tris, uint32_t count) const;
  uint32_t build(uint32_t pair, int lane, uint32_t begin, uint32_t end, std::vector<uint32_t>& perm,
                 const std::vector<Vec3>& centroids, uint32_t level);
  void set_lane(NodePair& n, int lane, const Box& b) const;

  std::shared_ptr<const ClosestMesh> mesh_;
  Box root_box_{};
  uint32_t root_first_ = 0, root_count_ = 0;
  std::vector<NodePair> pairs_;
  std::vector<ClosestMesh::Corners> leaf_corners_;  // triangles in leaf order, for locality
  std::vector<uint32_t> leaf_ids_;
  std::vector<uint32_t> slot_of_;    // per triangle: its slot in the leaf arrays
  std::vector<uint32_t> leaf_pair_;  // per triangle: the pair and lane of its leaf
  std::vector<uint8_t> leaf_lane_;   // (a root leaf: pair UINT32_MAX)
  uint32_t depth_ = 0;
};

}  // namespace vfix::geometry
