// vfix's OBB tree on its own: its searches are exact from any starting
// candidate (the coherent query's certification must not depend on where
// the walk stopped), and nearest() searches what its radius promises.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "../concurrency/sanitizer_build.hpp"
#include "closest_test_support.hpp"
#include "geometry/large_mesh_generator.hpp"
#include "geometry/obb_tree.hpp"
#include "geometry/query_workloads.hpp"
#include "geometry/shape_generators.hpp"

namespace vfix::geometry {
namespace {

// A torus and a thin slab (two sheets 0.2 mm apart): a walk that starts on
// the wrong sheet or the wrong side of the hole stops at a local minimum
// that is not the answer.
std::vector<TriangleMesh> meshes() {
  TriangleMesh slab = make_cube(0.02, 8);
  for (Vec3& v : slab.vertices) v.z() *= 0.005;
  return {make_torus(0.02, 0.008, 48, 24), slab,
          make_large_mesh({.target_triangles = 20000, .kind = SurfaceKind::kBumpy})};
}

TEST(ClosestObbTree, SearchesAreExactFromAnyStartingTriangle) {
  std::mt19937_64 rng(17);
  for (const TriangleMesh& m : meshes()) {
    const auto mesh = ClosestMesh::build(m);
    const ObbTree tree(mesh);
    const BruteForceClosest brute(mesh);
    std::uniform_int_distribution<uint32_t> any(0, static_cast<uint32_t>(mesh->triangle_count() - 1));
    size_t corrected = 0;
    for (const Vec3& p : random_points_near_surface(*mesh, vfix::test::kSanitized ? 60 : 400, 0.01, 5)) {
      const ClosestPoint ref = brute.closest(p);
      uint32_t t = any(rng);
      PointTriangleResult r = mesh->test(t, p);
      tree.search_from(p, t, r);
      ASSERT_TRUE(test::same_answer(mesh->finish(p, t, r), ref)) << "search_from at " << p.transpose();
      t = any(rng);
      const ObbTree::Refined how = tree.refine(p, t, r, 64);
      corrected += how.corrected;
      ASSERT_TRUE(test::same_answer(mesh->finish(p, t, r), ref)) << "refine at " << p.transpose();
      EXPECT_EQ(r.dist2, tree.test(t, p).dist2);
    }
    EXPECT_GT(corrected, 0u) << "some walks stopped short and the search corrected them";
  }
}

TEST(ClosestObbTree, NearestSearchesWithinItsRadius) {
  const auto mesh = ClosestMesh::build(make_icosphere(0.03, 3));
  const ObbTree tree(mesh);
  const BruteForceClosest brute(mesh);
  for (const Vec3& p : random_points_near_surface(*mesh, 200, 0.01, 6)) {
    const double d = brute.closest(p).distance;
    uint32_t t = UINT32_MAX;
    PointTriangleResult r{};
    r.dist2 = std::numeric_limits<double>::infinity();
    // Below the distance nothing is promised; what it does return is real.
    tree.nearest(p, 0.999 * d, t, r);
    if (t != UINT32_MAX) {
      EXPECT_EQ(r.dist2, mesh->test(t, p).dist2);
    }
    t = UINT32_MAX;
    r.dist2 = std::numeric_limits<double>::infinity();
    tree.nearest(p, 1.001 * d + 1e-12, t, r);
    ASSERT_NE(t, UINT32_MAX);
    EXPECT_NEAR(std::sqrt(r.dist2), d, 1e-9 * d + 1e-15);
  }
}

TEST(ClosestObbTree, OneLeafTree) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  const auto mesh = ClosestMesh::build(m);
  const ObbTree tree(mesh);
  EXPECT_EQ(tree.depth(), 1u);
  uint32_t t = 0;
  PointTriangleResult r{};
  tree.refine(Vec3(0.2, 0.2, 1), t, r, 64);
  EXPECT_EQ(t, 0u);
  EXPECT_NEAR(r.dist2, 1.0, 1e-15);
}

}  // namespace
}  // namespace vfix::geometry
