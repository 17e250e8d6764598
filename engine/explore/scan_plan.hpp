// Scan planning, the paper's section 3.2 and Fig. 9a: the user picks a
// start point and via points; their projection onto the robot's XY plane
// bounds the region to explore, and a raster pattern P_XY covering it is
// generated; "P_XY combined with the current Z coordinate of the robot in
// real-time were sent as command positions to the slave hybrid motion/force
// MLC" (autonomous_scan does that, following the plan by arc length).
//
// The start and via points, in order, are the vertices of a simple polygon
// (closed back to the start). The plan is a boustrophedon: lines along +x
// and -x, `spacing` apart along y, each cut to the polygon. A non-convex
// polygon's lines fall into several pieces; those are grouped into cells
// ("patches": runs of lines whose pieces overlap one to one, the
// boustrophedon cell decomposition), each cell is rastered in one go, and
// cells follow each other nearest first, so the probe crosses the
// outside of the polygon only between cells. Lines are inset half a spacing
// from the region's y extent so that each line covers +-spacing/2.
//
// Thread: [main/modeler] (allocates); bad input throws
// std::invalid_argument naming the point or the value. Units m, frame W;
// z of the output is 0 (the force control finds the height).
#pragma once

#include <vfix/frames.hpp>

#include <cstddef>
#include <vector>

namespace vfix::explore {

struct ScanPlan {
  std::vector<Vec3> points;  // the path, from the start point, z = 0
  std::size_t lines = 0;     // raster line pieces
  std::size_t cells = 0;     // patches the region fell into
  double length = 0;         // m, along the path
  double coverage_length = 0;  // m, on raster lines (the rest is steps and transitions)
};

// region: the start point first, then the via points (x, y used; z
// ignored); at least 3, forming a simple polygon of non-zero area.
// spacing > 0 (m); a region thinner than one spacing gets one line through
// its middle.
ScanPlan plan_raster(const std::vector<Vec3>& region_W, double spacing);
// The same with the lines along the direction `angle` (rad, about +z from
// +x) instead of x.
ScanPlan plan_raster(const std::vector<Vec3>& region_W, double spacing, double angle);

// The line direction that makes the shortest path over the region (fewer
// turns, fewer cells: lines along the region's long side), found by NLopt
// (DIRECT-L, global on [0, pi): the length is piecewise smooth in the angle,
// with jumps where a line appears or a cell splits). The paper kept its
// lines parallel to the robot's x; a region drawn at an angle scans faster
// along itself. Returns the angle (rad); `length` gets the plan's length.
double shortest_raster_angle(const std::vector<Vec3>& region_W, double spacing,
                             double* length = nullptr);

}  // namespace vfix::explore
