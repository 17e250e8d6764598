// Curves carried onto a mesh through ClosestPointQuery. Until the real
// backends merge, a brute-force query (point-triangle closest point over
// every triangle) stands in for them here.
#include "geometry/brute_force_closest.hpp"
#include "geometry/closest_mesh.hpp"
#include "geometry/curve_projection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "geometry/phantom_generator.hpp"

namespace {

using namespace vfix::geometry;

PhantomParams coarse() {
  PhantomParams p;
  p.cells_x = p.cells_y = 30;
  return p;
}

TEST(CurveProjection, TheBruteForceReferenceIsRight) {
  TriangleMesh tri;
  tri.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  tri.triangles = {{0, 1, 2}};
  const BruteForceClosest q(ClosestMesh::build(tri));
  EXPECT_LT((q.closest(Vec3(0.2, 0.3, 5)).point - Vec3(0.2, 0.3, 0)).norm(), 1e-16);  // face
  EXPECT_EQ(q.closest(Vec3(-1, -2, 1)).point, Vec3(0, 0, 0));            // vertex
  EXPECT_LT((q.closest(Vec3(1, 1, 0)).point - Vec3(0.5, 0.5, 0)).norm(), 1e-15);  // edge
  EXPECT_EQ(q.closest(Vec3(0.5, -1, 0)).point, Vec3(0.5, 0, 0));
  EXPECT_FALSE(q.closest(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0)).valid());
}

TEST(CurveProjection, ALiftedPathLandsOnThePhantomTop) {
  const PhantomParams params = coarse();
  const TriangleMesh mesh = make_phantom(params);
  const BruteForceClosest query(ClosestMesh::build(mesh));
  PhantomPath path;
  path.points = 60;
  std::vector<Vec3> lifted = make_phantom_curve(params, path);
  for (Vec3& p : lifted) p.z() += 0.002;
  const Curve source = Curve::from_polyline(lifted);

  CurveProjectionOptions o;
  o.spacing = 1e-3;
  const ProjectedCurve out = project_curve_onto_mesh(source, query, o);
  ASSERT_GT(out.points.size(), 50u);
  EXPECT_EQ(out.curve.vertices(), out.points);
  for (const Vec3& p : out.points) {
    // On the top surface, exactly (to rounding), wherever it landed.
    EXPECT_NEAR(p.z(), phantom_mesh_height(params, p.x(), p.y()), 1e-15);
    EXPECT_LT(query.closest(p).distance, 1e-15);
  }
  // Straight down would be 2 mm at the vertices (a little more between
  // them, where the lifted chords cut under a convex top); on a slope the
  // surface is nearer.
  EXPECT_LE(out.max_offset, 0.0021);
  EXPECT_GT(out.rms_offset, 0.0015);
  EXPECT_NEAR(out.curve.length(), source.length(), 0.05 * source.length());
  // The polyline between samples stays close to the surface.
  double worst = 0;
  for (std::size_t k = 0; k + 1 < out.points.size(); ++k) {
    worst = std::max(worst, query.closest(0.5 * (out.points[k] + out.points[k + 1])).distance);
  }
  std::printf("[ measure  ] projection: %zu samples, offset max %.3f mm rms %.3f mm, midpoints within %.2f um of the mesh\n",
              out.points.size(), out.max_offset * 1e3, out.rms_offset * 1e3, worst * 1e6);
  EXPECT_LT(worst, 50e-6);  // 1 mm chords over 2 mm cells: sag and creases
}

TEST(CurveProjection, APathOnTheMeshStaysWhereItIs) {
  const PhantomParams params = coarse();
  const TriangleMesh mesh = make_phantom(params);
  const BruteForceClosest query(ClosestMesh::build(mesh));
  PhantomPath path;
  path.points = 40;
  path.on_mesh = true;
  const std::vector<Vec3> on = make_phantom_curve(params, path);
  const std::vector<Vec3> projected = project_points_onto_mesh(on, query);
  for (std::size_t i = 0; i < on.size(); ++i) EXPECT_LT((projected[i] - on[i]).norm(), 1e-15) << i;
}

TEST(CurveProjection, FailuresAreReported) {
  const TriangleMesh empty;
  const BruteForceClosest query(ClosestMesh::build(empty));
  const Curve c = Curve::from_polyline(std::vector<Vec3>{Vec3::Zero(), Vec3::UnitX()});
  try {
    project_curve_onto_mesh(c, query);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "project onto mesh (brute-force): no closest point for sample 0 (empty mesh?)");
  }
  EXPECT_THROW(project_curve_onto_mesh(Curve(), query), std::invalid_argument);
  CurveProjectionOptions bad;
  bad.spacing = 0;
  EXPECT_THROW(project_curve_onto_mesh(c, query, bad), std::invalid_argument);
  // Everything onto one point: a single-triangle mesh far below a short curve
  // still projects to distinct points; a single vertex does not.
  TriangleMesh point;
  point.vertices = {Vec3(0, 0, -1), Vec3(0, 0, -1), Vec3(0, 0, -1)};
  point.triangles = {{0, 1, 2}};
  const BruteForceClosest degenerate(ClosestMesh::build(point));
  EXPECT_THROW(project_curve_onto_mesh(c, degenerate), std::runtime_error);
}

}  // namespace
