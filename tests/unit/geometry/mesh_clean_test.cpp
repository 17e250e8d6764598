// clean() and analyse() on meshes built here: welding, dropping, orienting,
// and the topology the report gives for the classic broken cases.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "geometry/mesh_clean.hpp"
#include "geometry/mesh_report.hpp"

namespace {

using vfix::geometry::analyse;
using vfix::geometry::clean;
using vfix::geometry::MeshReport;
using vfix::geometry::Triangle;
using vfix::geometry::TriangleMesh;
using vfix::geometry::Vec3;

// An axis-aligned cube, 12 outward triangles, appended to `m`.
void add_cube(TriangleMesh& m, const Vec3& lo, double size) {
  const auto base = static_cast<uint32_t>(m.vertices.size());
  for (int i = 0; i < 8; ++i) {
    const Vec3 c((i == 1 || i == 2 || i == 5 || i == 6) ? 1 : 0, (i == 2 || i == 3 || i == 6 || i == 7) ? 1 : 0,
                 i >= 4 ? 1 : 0);
    m.vertices.push_back(lo + size * c);
  }
  const int q[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const auto& f : q) {
    m.triangles.push_back({base + uint32_t(f[0]), base + uint32_t(f[1]), base + uint32_t(f[2])});
    m.triangles.push_back({base + uint32_t(f[0]), base + uint32_t(f[2]), base + uint32_t(f[3])});
  }
}

TriangleMesh cube(double size = 1.0) {
  TriangleMesh m;
  add_cube(m, Vec3::Zero(), size);
  return m;
}

// Every triangle with its own three vertices, as binary STL stores them.
TriangleMesh soup(const TriangleMesh& m) {
  TriangleMesh s;
  for (const Triangle& t : m.triangles) {
    const auto b = static_cast<uint32_t>(s.vertices.size());
    for (uint32_t i : t) s.vertices.push_back(m.vertices[i]);
    s.triangles.push_back({b, b + 1, b + 2});
  }
  return s;
}

void flip(Triangle& t) { std::swap(t[1], t[2]); }

TEST(MeshClean, AClosedCubeIsLeftAsItIs) {
  TriangleMesh m = cube();
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.triangles, 12u);
  EXPECT_EQ(r.welded_vertices + r.degenerate_triangles + r.duplicate_triangles + r.flipped_triangles, 0u);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.orientable);
  EXPECT_FALSE(r.orientation_changed);
  EXPECT_EQ(r.components, 1u);
  ASSERT_TRUE(r.volume);
  EXPECT_DOUBLE_EQ(*r.volume, 1.0);
  EXPECT_DOUBLE_EQ(r.area, 6.0);
  EXPECT_EQ(r.bbox_min, Vec3::Zero());
  EXPECT_EQ(r.bbox_max, Vec3::Ones());
  EXPECT_TRUE(r.warnings.empty());
}

TEST(MeshClean, WeldsTheVerticesOfATriangleSoup) {
  TriangleMesh m = soup(cube());
  ASSERT_EQ(m.vertices.size(), 36u);
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.welded_vertices, 28u);
  EXPECT_EQ(r.unused_vertices, 0u);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_TRUE(r.closed);
  EXPECT_DOUBLE_EQ(*r.volume, 1.0);
}

TEST(MeshClean, WeldingIsExactButTreatsMinusZeroAsZero) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0, 0, 0}, {1, 0, 0}, {0, std::nextafter(1.0, 2.0), 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  MeshReport r;
  clean(m, r);
  // -0 == 0 and the two (1,0,0) merge; the one-ulp-apart (0,1,0) does not.
  EXPECT_EQ(r.welded_vertices, 2u);
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_EQ(r.triangles, 2u);
}

TEST(MeshClean, ExactWeldingLeavesARoundedVertexApartAToleranceMergesIt) {
  TriangleMesh m = soup(cube());
  m.vertices[0].x() += 1e-12;  // one corner written with rounding
  MeshReport exact;
  TriangleMesh a = m;
  clean(a, exact);
  EXPECT_FALSE(exact.closed);
  EXPECT_GT(exact.boundary_edges, 0u);
  vfix::geometry::CleanOptions o;
  o.weld_tolerance = 1e-9;
  MeshReport near;
  clean(m, near, o);
  EXPECT_EQ(near.welded_vertices, 28u);
  EXPECT_EQ(near.unused_vertices, 0u);
  EXPECT_TRUE(near.closed);
  EXPECT_EQ(near.weld_tolerance, 1e-9);
}

TEST(MeshClean, ToleranceWeldingIsTransitive) {
  // a~b and b~c within the tolerance, a and c not: all three merge, in any order.
  TriangleMesh m;
  m.vertices = {{1.2e-9, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.6e-9, 0, 0}, {0, 0, 1}, {0, 0, 0}, {0, 1, 1}};
  m.triangles = {{0, 1, 2}, {3, 1, 4}, {5, 2, 6}};
  vfix::geometry::CleanOptions o;
  o.weld_tolerance = 1e-9;
  MeshReport r;
  clean(m, r, o);
  EXPECT_EQ(r.welded_vertices, 2u);
  EXPECT_EQ(r.vertices, 5u);
}

TEST(MeshClean, DropsDegenerateTrianglesAndTheVerticesOnlyTheyUsed) {
  TriangleMesh m = cube();
  m.vertices.push_back({0.5, 0, 0});  // on the edge 0-1: collinear, exactly
  m.triangles.push_back({0, 8, 1});
  m.triangles.push_back({0, 0, 5});   // a repeated corner
  m.vertices.push_back({0.25, 0.25, 0.25});
  m.triangles.push_back({9, 9, 9});
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.degenerate_triangles, 3u);
  EXPECT_EQ(r.unused_vertices, 2u);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.triangles, 12u);
  EXPECT_TRUE(r.closed);
}

TEST(MeshClean, ANearlyFlatTriangleIsNotDegenerate) {
  // Collinearity is exact: a sliver with positive area stays.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5, 1e-300, 0}};
  m.triangles = {{0, 1, 2}};
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_EQ(r.triangles, 1u);
}

TEST(MeshClean, DropsDuplicatesInEitherOrientationAndKeepsStiffnessAligned) {
  TriangleMesh m = cube();
  for (std::size_t i = 0; i < m.triangles.size(); ++i) m.triangle_stiffness.push_back(double(i));
  m.triangles.push_back(m.triangles[3]);
  m.triangle_stiffness.push_back(99);
  Triangle reversed = m.triangles[7];
  flip(reversed);
  m.triangles.push_back({reversed[1], reversed[2], reversed[0]});
  m.triangle_stiffness.push_back(98);
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.duplicate_triangles, 2u);
  EXPECT_EQ(r.triangles, 12u);
  ASSERT_EQ(m.triangle_stiffness.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(m.triangle_stiffness[i], double(i));
  EXPECT_TRUE(r.closed);
}

TEST(MeshClean, FlippedTrianglesAreTurnedBack) {
  TriangleMesh m = cube();
  const TriangleMesh original = m;
  flip(m.triangles[0]);
  flip(m.triangles[5]);
  flip(m.triangles[11]);
  EXPECT_EQ(analyse(m).inconsistent_edges, 9u) << "the test must start broken";
  EXPECT_FALSE(analyse(m).closed);
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.flipped_triangles, 3u);
  EXPECT_TRUE(r.orientation_changed);
  EXPECT_EQ(r.inconsistent_edges, 0u);
  EXPECT_TRUE(r.closed);
  EXPECT_DOUBLE_EQ(*r.volume, 1.0);
  EXPECT_EQ(m.triangles, original.triangles);
}

TEST(MeshClean, AnInsideOutCubeIsTurnedOutward) {
  TriangleMesh m = cube(2.0);
  for (Triangle& t : m.triangles) flip(t);
  ASSERT_LT(*analyse(m).volume, 0);
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.flipped_triangles, 12u);
  EXPECT_DOUBLE_EQ(*r.volume, 8.0);
}

TEST(MeshClean, ACubeWithOneFaceMissingIsOpenWithFourBoundaryEdges) {
  TriangleMesh m = cube();
  m.triangles.resize(10);
  MeshReport r;
  clean(m, r);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_edges, 4u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.non_manifold_vertices, 0u);
  EXPECT_EQ(r.closed_components, 0u);
  EXPECT_FALSE(r.volume);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "open: 4 boundary edges (a hole or a sheet); inside and outside are not defined there");
}

TEST(MeshClean, AnOpenSurfaceKeepsTheOrientationMostTrianglesHave) {
  TriangleMesh m = cube();
  m.triangles.resize(10);
  flip(m.triangles[4]);
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.flipped_triangles, 1u);
  EXPECT_EQ(r.inconsistent_edges, 0u);
}

TEST(MeshClean, TwoCubesSharingAnEdgeAreNonManifoldThere) {
  TriangleMesh m = cube();
  add_cube(m, Vec3(1, 1, 0), 1.0);  // its edge x=1,y=1 is the first cube's edge
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.welded_vertices, 2u);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_EQ(r.non_manifold_vertices, 2u);  // the shared edge's two ends
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.flipped_triangles, 0u);
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w == "non-manifold: 1 edge shared by three or more triangles";
  EXPECT_TRUE(warned);
}

TEST(MeshClean, ABowTieVertexIsNonManifold) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.non_manifold_vertices, 1u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.boundary_edges, 6u);
  EXPECT_EQ(r.components, 1u);
}

TEST(MeshClean, TwoSeparateCubesAreTwoClosedComponents) {
  TriangleMesh m = cube();
  add_cube(m, Vec3(5, 0, 0), 2.0);
  for (std::size_t t = 12; t < 24; ++t) flip(m.triangles[t]);  // the second one inside out
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.closed_components, 2u);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.flipped_triangles, 12u);
  ASSERT_TRUE(r.volume);
  EXPECT_DOUBLE_EQ(*r.volume, 9.0);
}

TEST(MeshClean, ACavityFacesInward) {
  TriangleMesh m = cube(3.0);
  add_cube(m, Vec3(1, 1, 1), 1.0);  // inside the first, also outward as given
  MeshReport r;
  clean(m, r);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.flipped_triangles, 12u);
  ASSERT_TRUE(r.volume);
  EXPECT_DOUBLE_EQ(*r.volume, 26.0);
}

TEST(MeshClean, AMoebiusStripIsNotOrientable) {
  TriangleMesh m;
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n, twist = a / 2;
    const Vec3 c(std::cos(a), std::sin(a), 0);
    const Vec3 d = 0.3 * (std::cos(twist) * c + std::sin(twist) * Vec3::UnitZ());
    m.vertices.push_back(c + d);
    m.vertices.push_back(c - d);
  }
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t a = 2 * i, b = 2 * i + 1;
    // The last strip joins top to bottom: the half twist.
    const uint32_t c = i + 1 < n ? 2 * (i + 1) : 1, d = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    m.triangles.push_back({a, b, d});
    m.triangles.push_back({a, d, c});
  }
  MeshReport r;
  clean(m, r);
  EXPECT_FALSE(r.orientable);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_edges, 2u * n);
}

TEST(MeshReport, TextAndJsonCarryTheFacts) {
  TriangleMesh m = cube();
  m.triangles.resize(10);
  MeshReport r;
  r.file = "open.obj";
  r.format = "obj";
  clean(m, r);
  const std::string text = vfix::geometry::format_report_text(r);
  EXPECT_NE(text.find("closed     no\n"), std::string::npos) << text;
  EXPECT_NE(text.find("edges      4 boundary, 0 non-manifold, 0 inconsistently oriented\n"),
            std::string::npos) << text;
  EXPECT_NE(text.find("warning: open: 4 boundary edges"), std::string::npos) << text;
}

}  // namespace
