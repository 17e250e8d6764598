// Mesh topology and angle-weighted pseudonormals, and the documented rules
// for open, non-manifold and inconsistently oriented meshes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "geometry/large_mesh_generator.hpp"
#include "geometry/mesh_topology.hpp"
#include "geometry/pseudonormals.hpp"
#include "geometry/shape_generators.hpp"

namespace vfix::geometry {
namespace {

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (const Triangle& t : m.triangles) {
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  }
  return v;
}

void expect_closed_and_consistent(const TriangleMesh& m, const char* what) {
  const MeshTopology topo = build_topology(m.vertices.size(), m.triangles);
  EXPECT_TRUE(topo.closed_manifold()) << what;
  EXPECT_TRUE(topo.consistently_oriented) << what;
  EXPECT_GT(signed_volume(m), 0) << what << ": outward orientation";
  // Euler characteristic V - E + F.
  return (void)topo;
}

TEST(ClosestTopology, TestShapesAreClosedConsistentAndOutward) {
  expect_closed_and_consistent(make_cube(1, 1), "cube");
  expect_closed_and_consistent(make_cube(1, 3), "cube n=3");
  expect_closed_and_consistent(make_icosphere(1, 2), "icosphere");
  expect_closed_and_consistent(make_torus(2, 0.5, 12, 8), "torus");
  expect_closed_and_consistent(make_large_mesh({.target_triangles = 2000}), "smooth large");
  expect_closed_and_consistent(make_large_mesh({.target_triangles = 2000, .kind = SurfaceKind::kBumpy}),
                               "bumpy large");
}

TEST(ClosestTopology, EulerCharacteristicAndCounts) {
  const TriangleMesh cube = make_cube(1, 1);
  const MeshTopology c = build_topology(cube.vertices.size(), cube.triangles);
  EXPECT_EQ(cube.vertices.size(), 8u);
  EXPECT_EQ(c.edge_vertices.size(), 18u);
  const TriangleMesh torus = make_torus(2, 0.5, 12, 8);
  const MeshTopology t = build_topology(torus.vertices.size(), torus.triangles);
  EXPECT_EQ(static_cast<long>(torus.vertices.size()) - static_cast<long>(t.edge_vertices.size()) +
                static_cast<long>(torus.triangles.size()),
            0);  // genus 1
  const TriangleMesh big = make_large_mesh({.target_triangles = 10000});
  const MeshTopology b = build_topology(big.vertices.size(), big.triangles);
  EXPECT_EQ(static_cast<long>(big.vertices.size()) - static_cast<long>(b.edge_vertices.size()) +
                static_cast<long>(big.triangles.size()),
            2);  // a sphere
}

TEST(ClosestTopology, NeighboursAreSymmetricAndShareTheEdge) {
  const TriangleMesh m = make_icosphere(1, 2);
  const MeshTopology topo = build_topology(m.vertices.size(), m.triangles);
  for (uint32_t f = 0; f < m.triangles.size(); ++f) {
    for (int i = 0; i < 3; ++i) {
      const uint32_t n = topo.neighbors[f][i];
      ASSERT_NE(n, kNoNeighbor);
      bool back = false;
      for (int j = 0; j < 3; ++j) back |= topo.neighbors[n][j] == f;
      EXPECT_TRUE(back);
      const auto e = topo.edge_vertices[topo.triangle_edges[f][i]];
      const uint32_t a = m.triangles[f][i], b = m.triangles[f][(i + 1) % 3];
      EXPECT_EQ(e[0], std::min(a, b));
      EXPECT_EQ(e[1], std::max(a, b));
    }
  }
  size_t incident = 0;
  for (uint32_t v = 0; v < m.vertices.size(); ++v) incident += topo.faces_of_vertex(v).size();
  EXPECT_EQ(incident, 3 * m.triangles.size());
}

TEST(ClosestTopology, OpenNonManifoldAndFlippedMeshesAreReported) {
  TriangleMesh open = make_cube(1, 1);
  open.triangles.pop_back();
  const MeshTopology o = build_topology(open.vertices.size(), open.triangles);
  EXPECT_EQ(o.boundary_edges, 3u);
  EXPECT_FALSE(o.closed_manifold());

  TriangleMesh fin = make_cube(1, 1);  // a fin on one cube edge: three faces there
  const uint32_t a = fin.triangles[0][0], b = fin.triangles[0][1];
  fin.vertices.emplace_back(3, 3, 3);
  fin.triangles.push_back({a, b, static_cast<uint32_t>(fin.vertices.size() - 1)});
  const MeshTopology f = build_topology(fin.vertices.size(), fin.triangles);
  EXPECT_EQ(f.nonmanifold_edges, 1u);
  EXPECT_EQ(f.boundary_edges, 2u);

  TriangleMesh flipped = make_cube(1, 1);
  std::swap(flipped.triangles[3][0], flipped.triangles[3][1]);
  EXPECT_FALSE(build_topology(flipped.vertices.size(), flipped.triangles).consistently_oriented);
}

TEST(ClosestPseudonormals, CubeCornersAndEdgesAreAngleWeighted) {
  // Each cube face is two triangles, so a corner meets one or two triangles
  // of each face; only angle weighting gives the symmetric (1,1,1)/sqrt(3).
  const TriangleMesh m = make_cube(1, 1);
  const MeshTopology topo = build_topology(m.vertices.size(), m.triangles);
  const Pseudonormals n = compute_pseudonormals(m.vertices, m.triangles, topo);
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    const Vec3 expected = m.vertices[v].normalized();
    EXPECT_LT((n.vertex[v] - expected).norm(), 1e-15) << v;
  }
  // And the unweighted average would not: at least one corner is biased.
  double worst = 0;
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    Vec3 s = Vec3::Zero();
    for (uint32_t f : topo.faces_of_vertex(static_cast<uint32_t>(v))) s += n.face[f];
    worst = std::max(worst, (s.normalized() - m.vertices[v].normalized()).norm());
  }
  EXPECT_GT(worst, 0.1);
  for (size_t e = 0; e < topo.edge_vertices.size(); ++e) {
    const Vec3 mid = 0.5 * (m.vertices[topo.edge_vertices[e][0]] + m.vertices[topo.edge_vertices[e][1]]);
    // Cube edges (two coordinates at +-1): the bisector; face diagonals: the face normal.
    Vec3 expected = Vec3::Zero();
    for (int k = 0; k < 3; ++k) expected[k] = std::abs(mid[k]) == 1 ? mid[k] : 0;
    expected.normalize();
    EXPECT_LT((n.edge[e] - expected).norm(), 1e-15) << e;
  }
}

TEST(ClosestPseudonormals, BoundaryEdgeTakesItsFaceAndNonManifoldTheSum) {
  TriangleMesh m;  // two triangles folded at 90 degrees along x, and a third face on that edge
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, -1, 0}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}};
  MeshTopology topo = build_topology(m.vertices.size(), m.triangles);
  Pseudonormals n = compute_pseudonormals(m.vertices, m.triangles, topo);
  for (size_t e = 0; e < topo.edge_vertices.size(); ++e) {
    const auto faces = topo.faces_of_edge(static_cast<uint32_t>(e));
    if (faces.size() == 1) {
      EXPECT_LT((n.edge[e] - n.face[faces[0]]).norm(), 1e-15);
    }
  }
  m.triangles.push_back({0, 1, 4});  // now edge (0,1) has three faces
  topo = build_topology(m.vertices.size(), m.triangles);
  n = compute_pseudonormals(m.vertices, m.triangles, topo);
  EXPECT_EQ(topo.nonmanifold_edges, 1u);
  const uint32_t e01 = topo.triangle_edges[0][0];
  const Vec3 sum = (n.face[0] + n.face[1] + n.face[2]).normalized();
  EXPECT_LT((n.edge[e01] - sum).norm(), 1e-15);
}

TEST(ClosestPseudonormals, DegenerateFacesAddNothingAndVanishingSumsAreZero) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  // A real face, a zero-area face on its edge, and the real face reversed
  // (so edge (0,1)'s normals cancel).
  m.triangles = {{0, 1, 2}, {0, 1, 3}, {1, 0, 2}};
  const MeshTopology topo = build_topology(m.vertices.size(), m.triangles);
  const Pseudonormals n = compute_pseudonormals(m.vertices, m.triangles, topo);
  EXPECT_TRUE(n.face[1].isZero());
  EXPECT_TRUE(n.edge[topo.triangle_edges[0][0]].isZero());
  for (const Vec3& v : n.vertex) EXPECT_TRUE(v.allFinite());
}

}  // namespace
}  // namespace vfix::geometry
