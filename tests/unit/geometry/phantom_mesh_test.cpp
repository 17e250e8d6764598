// The phantom mesh: closed, watertight, outward, the right size and volume,
// at every resolution it is asked for.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "geometry/phantom_generator.hpp"

namespace {

using namespace vfix::geometry;

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (const Triangle& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v / 6;
}

// Watertight and consistently oriented: each directed edge is used once and
// its reverse once, i.e. every edge has exactly two triangles, opposite.
::testing::AssertionResult watertight(const TriangleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const Triangle& t = m.triangles[i];
    for (int k = 0; k < 3; ++k) {
      if (t[k] >= m.vertices.size()) return ::testing::AssertionFailure() << "triangle " << i << " index out of range";
      if (t[k] == t[(k + 1) % 3]) return ::testing::AssertionFailure() << "triangle " << i << " repeats a vertex";
      if (++directed[{t[k], t[(k + 1) % 3]}] > 1) {
        return ::testing::AssertionFailure() << "edge " << t[k] << "->" << t[(k + 1) % 3] << " used twice the same way";
      }
    }
    const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    if (!(n.norm() > 0)) return ::testing::AssertionFailure() << "triangle " << i << " is degenerate";
  }
  for (const auto& [e, count] : directed) {
    if (!directed.count({e.second, e.first})) {
      return ::testing::AssertionFailure() << "edge " << e.first << "-" << e.second << " has one triangle";
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(PhantomMesh, IsWatertightAndConsistentlyOrientedAtEveryResolution) {
  for (std::size_t target : {3000u, 8000u, 30000u, 100000u}) {
    PhantomParams p;
    p.cells_x = p.cells_y = phantom_cells_for(target);
    const TriangleMesh m = make_phantom(p);
    EXPECT_TRUE(watertight(m)) << target;
    EXPECT_NEAR(static_cast<double>(m.triangles.size()), static_cast<double>(target), 0.05 * static_cast<double>(target));
    // Euler characteristic of a sphere: V - E + F = 2, with E = 3F / 2.
    EXPECT_EQ(static_cast<long>(m.vertices.size()) - static_cast<long>(m.triangles.size()) / 2, 2);
  }
}

TEST(PhantomMesh, DefaultIsAboutSixtyBySixtyByTwentyMillimetres) {
  const PhantomParams p;
  const TriangleMesh m = make_phantom(p);
  EXPECT_EQ(m.triangles.size(), 7920u);
  Vec3 lo = m.vertices[0], hi = m.vertices[0];
  for (const Vec3& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_EQ(lo, Vec3(0, 0, 0));
  EXPECT_EQ(hi.x(), 0.060);
  EXPECT_EQ(hi.y(), 0.060);
  std::printf("[ measure  ] phantom: %zu triangles, height %.2f mm, volume %.3f cm^3\n", m.triangles.size(),
              hi.z() * 1e3, phantom_volume(p) * 1e6);
  EXPECT_GT(hi.z(), 0.017);
  EXPECT_LT(hi.z(), 0.0205);
  EXPECT_TRUE(m.triangle_stiffness.empty());
}

TEST(PhantomMesh, OutwardVolumeConvergesToTheHeightFieldIntegral) {
  PhantomParams p;
  const double exact = phantom_volume(p);
  double previous_error = 1;
  for (uint32_t cells : {30u, 60u, 120u}) {
    p.cells_x = p.cells_y = cells;
    const double v = signed_volume(make_phantom(p));
    const double error = std::abs(v - exact) / exact;
    EXPECT_GT(v, 0) << "outward";
    EXPECT_LT(error, 1e-4) << cells;  // 1.2e-5 at 1 mm cells
    EXPECT_LT(error, previous_error / 3) << "second order in the cell size";
    previous_error = error;
  }
  // The analytic integral itself, against a fine midpoint rule.
  double sum = 0;
  const int n = 600;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) sum += phantom_height(p, (i + 0.5) * p.size_x / n, (j + 0.5) * p.size_y / n);
  }
  EXPECT_NEAR(sum * p.size_x * p.size_y / (n * n), exact, 1e-6 * exact);
}

TEST(PhantomMesh, TopFacesUpBottomFacesDown) {
  const TriangleMesh m = make_phantom(PhantomParams{});
  int up = 0, down = 0, side = 0;
  for (const Triangle& t : m.triangles) {
    const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
    const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3;
    if (n.z() > 0.1) {
      ++up;
    } else if (n.z() < -0.999) {
      ++down;
      EXPECT_EQ(c.z(), 0);
    } else {
      ++side;  // outward: away from the block's vertical axis
      EXPECT_GT(n.dot(c - Vec3(0.03, 0.03, c.z())), 0);
    }
  }
  EXPECT_EQ(up, 7200);
  EXPECT_EQ(down, 240);
  EXPECT_EQ(side, 480);
}

TEST(PhantomMesh, MeshHeightInterpolatesTheTriangles) {
  PhantomParams p;
  p.cells_x = 7;  // uneven cells, to catch an index slip
  p.cells_y = 5;
  const TriangleMesh m = make_phantom(p);
  for (double x = 0.0004; x < 0.06; x += 0.0031) {
    for (double y = 0.0002; y < 0.06; y += 0.0027) {
      // The top triangle under (x, y), found the slow way.
      bool found = false;
      for (std::size_t i = 0; i < 2u * 7 * 5 && !found; ++i) {
        const Triangle& t = m.triangles[i];
        const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
        const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
        const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
        const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
        if (l1 < -1e-12 || l2 < -1e-12 || l1 + l2 > 1 + 1e-12) continue;
        found = true;
        EXPECT_NEAR(phantom_mesh_height(p, x, y), a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z()), 1e-15);
      }
      EXPECT_TRUE(found) << x << " " << y;
    }
  }
}

TEST(PhantomMesh, BadParametersAreRefused) {
  PhantomParams p;
  p.cells_x = 1;
  EXPECT_THROW(make_phantom(p), std::invalid_argument);
  p = PhantomParams{};
  p.bumps.push_back({0.03, 0.03, -0.05, 0.01});  // digs through the bottom
  EXPECT_THROW(make_phantom(p), std::invalid_argument);
  p = PhantomParams{};
  p.bumps[0].sigma = 0;
  EXPECT_THROW(make_phantom(p), std::invalid_argument);
  p = PhantomParams{};
  p.size_x = -1;
  EXPECT_THROW(make_phantom(p), std::invalid_argument);
}

}  // namespace
