#include "explore/scan_plan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace vfix::explore {
namespace {

// Even-odd inside test of the region, for checking that the raster stays in it.
bool inside(const std::vector<Vec3>& poly, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec3& a = poly[i];
    const Vec3& b = poly[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

TEST(ScanPlan, RectangleIsOneCellOfEvenlySpacedLines) {
  const std::vector<Vec3> region{{0, 0, 0}, {0.05, 0, 0}, {0.05, 0.03, 0}, {0, 0.03, 0}};
  const ScanPlan p = plan_raster(region, 0.003);
  EXPECT_EQ(p.cells, 1u);
  EXPECT_EQ(p.lines, 10u);
  // Lines half a pitch in from the edges, each 50 mm long.
  EXPECT_NEAR(p.coverage_length, 10 * 0.05, 1e-12);
  EXPECT_NEAR(p.points[1].y(), 0.0015, 1e-12);
  EXPECT_NEAR(p.points.back().y(), 0.0285, 1e-12);
  // From the start point, boustrophedon: consecutive lines alternate in x.
  EXPECT_EQ(p.points.front(), Vec3(0, 0, 0));
  EXPECT_NEAR(p.points[1].x(), 0, 1e-12);
  EXPECT_NEAR(p.points[2].x(), 0.05, 1e-12);
  EXPECT_NEAR(p.points[3].x(), 0.05, 1e-12);
  EXPECT_NEAR(p.points[4].x(), 0, 1e-12);
  double len = 0;
  for (std::size_t i = 1; i < p.points.size(); ++i) len += (p.points[i] - p.points[i - 1]).norm();
  EXPECT_NEAR(p.length, len, 1e-12);
}

TEST(ScanPlan, UShapeFallsIntoCellsAndStaysInsideOnLines) {
  // A U: two arms joined at the bottom, the gap between them not to scan.
  const std::vector<Vec3> u{{0, 0, 0},     {0.03, 0, 0},     {0.03, 0.03, 0}, {0.02, 0.03, 0},
                            {0.02, 0.01, 0}, {0.01, 0.01, 0}, {0.01, 0.03, 0}, {0, 0.03, 0}};
  const ScanPlan p = plan_raster(u, 0.002);
  EXPECT_GE(p.cells, 3u);  // the base, then each arm
  // Every horizontal segment is a raster line inside the U, but for the
  // transitions between cells (at most cells - 1 of them).
  std::size_t outside = 0;
  for (std::size_t i = 1; i + 1 < p.points.size(); ++i) {
    const Vec3& a = p.points[i];
    const Vec3& b = p.points[i + 1];
    if (std::abs(a.y() - b.y()) > 1e-12) continue;
    if (!inside(u, 0.5 * (a.x() + b.x()), a.y())) ++outside;
  }
  EXPECT_LE(outside, p.cells - 1);
  // Lines covered: the base (10 mm, 5 lines at 2 mm) full width, the arms 10 lines each 10 mm.
  EXPECT_NEAR(p.coverage_length, 5 * 0.03 + 2 * 10 * 0.01, 1e-9);
}

TEST(ScanPlan, RejectsBadRegionsByName) {
  auto message = [](const std::vector<Vec3>& r, double s) {
    try {
      plan_raster(r, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}}, 0.1).find("at least 2 via points"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, 0.1).find("no area"), std::string::npos);
  // A bow tie crosses itself.
  EXPECT_NE(message({{0, 0, 0}, {2, 2, 0}, {2, 0, 0}, {0, 1, 0}}, 0.1).find("crosses itself"),
            std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {1, NAN, 0}}, 0.1).find("via point 2"),
            std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, 0).find("spacing"), std::string::npos);
  EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, 1e-9).find("100000 lines"),
            std::string::npos);
}

}  // namespace
}  // namespace vfix::explore

namespace vfix::explore {
namespace {

TEST(ScanPlan, AnAngleTurnsTheLinesAndTheShortestFollowsTheLongSide) {
  // A 40 x 10 mm strip drawn at 30 degrees.
  const double a = 30.0 * M_PI / 180.0;
  const Vec3 u(std::cos(a), std::sin(a), 0), v(-std::sin(a), std::cos(a), 0);
  const std::vector<Vec3> strip{Vec3::Zero(), 0.04 * u, 0.04 * u + 0.01 * v, 0.01 * v};
  const ScanPlan along = plan_raster(strip, 0.002, a);
  EXPECT_EQ(along.lines, 5u);
  // Lines run along u.
  const Vec3 d = (along.points[2] - along.points[1]).normalized();
  EXPECT_NEAR(std::abs(d.dot(u)), 1.0, 1e-9);
  double length = 0;
  const double best = shortest_raster_angle(strip, 0.002, &length);
  EXPECT_NEAR(std::fmod(best, M_PI), a, 0.02);
  EXPECT_LT(length, plan_raster(strip, 0.002).length);
  EXPECT_NEAR(length, along.length, 0.02 * along.length);
}

}  // namespace
}  // namespace vfix::explore
