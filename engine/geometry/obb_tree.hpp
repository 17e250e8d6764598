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
// NodePair (structure of arrays, float, two cache lines), so one pass of
// two-lane arithmetic tests both, and a coherent query's climb finds each
// sibling in the pair it is already reading. Near the surface the queries
// are bound by cache misses on new parts of the tree, so bytes per node
// count more than instructions.
//
// Exact: each box's axes are rounded to float first and its extents then
// measured in double against those float axes, then rounded outward to
// float, so the stored box holds its triangles. The test runs in double and
// prunes only beyond (1 + 1e-6) (d + 1e-14 (M + |p|))^2 (M = max |vertex
// coordinate|): the relative term covers the float axes' departure from
// orthonormal (~1e-7), the absolute one the rounding of the dot products.
// The exact point-triangle routine decides among the survivors.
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
  // triangle to p among those within min(radius, current best) of p (a
  // nearer-than-best triangle beyond the radius that the search happens to
  // meet is taken too).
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

  // [thread-safe, real-time safe] ClosestMesh::test, from the tree's copy.
  PointTriangleResult test(uint32_t t, const Vec3& p) const noexcept {
    return closest_on_triangle(p, slots_[slot_of_[t]].rec);
  }

  // [thread-safe, real-time safe] The coherent query's core
  // (coherent_closest.hpp): from candidate t, walk up to max_walk_steps
  // triangles towards the query's foot (point location by walking: across
  // the edge beyond which the query projects onto the current triangle's
  // plane), then search_from() there. Sets t and r (= test(t, p)) to the
  // exact nearest triangle; returns what the walk and the search did.
  // Works in the tree's slot order throughout: the walk's triangles, their
  // adjacency and the leaves the search reads are the same few cache lines.
  // The walk follows manifold edges only and stops at a boundary, a sliver
  // or the foot; the search does not depend on where it stopped.
  struct Refined {
    int walk_steps = 0;
    bool corrected = false;  // the search found a nearer triangle than the walk
  };
  Refined refine(const Vec3& p, uint32_t& t, PointTriangleResult& r, int max_walk_steps) const noexcept;

 private:
  // Box k-th axis a_k: the box is |x . a_k - c_k| <= h_k for k = 0, 1, 2.
  struct Box {
    Vec3 axis[3];
    double c[3], h[3];
  };
  // A node's two children, lane 0 and lane 1, in two cache lines. Boxes
  // are stored in float, rounded outward (set_lane), and tested in double.
  struct alignas(64) NodePair {
    float ax[3][2], ay[3][2], az[3][2];  // axis k of lane j: (ax[k][j], ay[k][j], az[k][j])
    float c[3][2], h[3][2];
    // Per lane: leaf: first slot | count << kCountShift (count > 0);
    // inner: its children's pair (count 0).
    uint32_t child[2];
  };
  static_assert(sizeof(NodePair) == 128);
  static constexpr uint32_t kCountShift = 29;
  static uint32_t child_first(uint32_t c) noexcept { return c & ((1u << kCountShift) - 1); }
  static uint32_t child_count(uint32_t c) noexcept { return c >> kCountShift; }
  // One triangle in the tree's order: its record and its neighbours as
  // slots, two cache lines.
  struct alignas(64) Slot {
    TriangleRecord rec;
    uint32_t nb[3];  // slot across edge i (manifold edges), else kNone
  };
  static_assert(sizeof(Slot) == 128);
  struct Query;

  void bounds(const NodePair& n, const Vec3& p, double b2[2]) const noexcept;
  void test_leaf(uint32_t first, uint32_t count, Query& q) const noexcept;
  int locate(const Vec3& p, uint32_t& s, int max_steps) const noexcept;
  void climb(uint32_t s, Query& q) const noexcept;
  void descend(uint32_t first, uint32_t count, double b2, Query& q) const noexcept;
  Box fit(const uint32_t* tris, uint32_t count) const;
  uint32_t build(uint32_t pair, int lane, uint32_t begin, uint32_t end, std::vector<uint32_t>& perm,
                 const std::vector<Vec3>& centroids, uint32_t level);
  void set_lane(NodePair& n, int lane, const Box& b) const;

  std::shared_ptr<const ClosestMesh> mesh_;
  Box root_box_{};
  uint32_t root_first_ = 0, root_count_ = 0;
  std::vector<NodePair> pairs_;
  std::vector<uint32_t> parent_;     // per pair: 2 * pair + lane of its parent node (kRoot: the root's children)
  std::vector<Slot> slots_;          // triangles in leaf order (a leaf's are consecutive)
  std::vector<uint32_t> leaf_ids_;   // per slot: the mesh's triangle id
  std::vector<uint32_t> slot_leaf_;  // per slot: 2 * pair + lane of its leaf (kRoot: the root is a leaf)
  std::vector<uint32_t> slot_of_;    // per triangle id: its slot
  uint32_t depth_ = 0;
};

}  // namespace vfix::geometry
