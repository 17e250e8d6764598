#include "explore/scan_plan.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

namespace vfix::explore {

namespace {

using Vec2 = Eigen::Vector2d;

struct Piece {
  double y, x0, x1;  // x0 < x1
};

struct Cell {
  std::vector<Piece> pieces;  // one per line, increasing y
  bool open = true;
};

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Proper or touching intersection of segments ab and cd.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](const Vec2& p, const Vec2& q, const Vec2& r, double side) {
    return side == 0 && std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) &&
           std::min(p.y(), q.y()) <= r.y() && r.y() <= std::max(p.y(), q.y());
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

std::string point_name(std::size_t i) {
  return i == 0 ? std::string("the start point") : "via point " + std::to_string(i);
}

void check_polygon(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  double area2 = 0;
  for (std::size_t i = 0; i < n; ++i) area2 += cross(p[i], p[(i + 1) % n]);
  double extent = 0;
  for (const Vec2& q : p) extent = std::max(extent, (q - p[0]).norm());
  if (!(std::abs(area2) > 1e-12 * extent * extent))
    throw std::invalid_argument("scan region: the start and via points enclose no area (collinear?)");
  // Non-adjacent edges must not meet: a self-intersecting outline has no
  // inside to raster. O(n^2) is nothing for the paper's hundred-odd points.
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;
      if (segments_meet(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
        throw std::invalid_argument("scan region: the outline crosses itself (edge from " +
                                    point_name(i) + " meets the edge from " + point_name(j) +
                                    ")");
    }
  }
}

// The polygon's pieces of the line at height y (even-odd, half-open at
// vertices so that a vertex on the line is counted once).
std::vector<Piece> cut(const std::vector<Vec2>& p, double y) {
  std::vector<double> xs;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    if ((a.y() <= y) == (b.y() <= y)) continue;
    xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
  }
  std::sort(xs.begin(), xs.end());
  std::vector<Piece> out;
  for (std::size_t i = 0; i + 1 < xs.size(); i += 2)
    if (xs[i + 1] > xs[i]) out.push_back(Piece{y, xs[i], xs[i + 1]});
  return out;
}

bool overlap(const Piece& a, const Piece& b) { return a.x0 < b.x1 && b.x0 < a.x1; }

// Boustrophedon cell decomposition: a piece continues the cell of the
// piece below when each overlaps only the other.
std::vector<Cell> decompose(const std::vector<std::vector<Piece>>& lines) {
  std::vector<Cell> cells;
  std::vector<std::size_t> below_cell;  // cell of each piece of the previous line
  const std::vector<Piece>* below = nullptr;
  for (const std::vector<Piece>& line : lines) {
    std::vector<std::size_t> here(line.size());
    for (std::size_t i = 0; i < line.size(); ++i) {
      std::size_t match = SIZE_MAX, matches = 0;
      if (below != nullptr) {
        for (std::size_t j = 0; j < below->size(); ++j) {
          if (!overlap(line[i], (*below)[j])) continue;
          ++matches;
          match = j;
        }
      }
      bool continues = matches == 1;
      if (continues) {
        std::size_t back = 0;
        for (const Piece& q : line) back += overlap(q, (*below)[match]) ? 1 : 0;
        continues = back == 1 && cells[below_cell[match]].open;
      }
      if (continues) {
        here[i] = below_cell[match];
      } else {
        here[i] = cells.size();
        cells.push_back(Cell{});
      }
      cells[here[i]].pieces.push_back(line[i]);
    }
    // A cell not continued on this line is finished.
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (std::find(here.begin(), here.end(), c) == here.end()) cells[c].open = false;
    below_cell = std::move(here);
    below = &line;
  }
  return cells;
}

// Appends one cell's raster, entering at the end nearest to `from`.
void raster_cell(const Cell& cell, Vec2& from, std::vector<Vec3>& out, double& covered) {
  const Piece& first = cell.pieces.front();
  const Piece& last = cell.pieces.back();
  const double d_first = std::min((Vec2(first.x0, first.y) - from).norm(),
                                  (Vec2(first.x1, first.y) - from).norm());
  const double d_last = std::min((Vec2(last.x0, last.y) - from).norm(),
                                 (Vec2(last.x1, last.y) - from).norm());
  const bool upward = d_first <= d_last;
  const Piece& entry = upward ? first : last;
  bool left_to_right =
      (Vec2(entry.x0, entry.y) - from).norm() <= (Vec2(entry.x1, entry.y) - from).norm();
  const std::size_t n = cell.pieces.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Piece& p = cell.pieces[upward ? k : n - 1 - k];
    const double xa = left_to_right ? p.x0 : p.x1, xb = left_to_right ? p.x1 : p.x0;
    out.emplace_back(xa, p.y, 0.0);
    out.emplace_back(xb, p.y, 0.0);
    covered += p.x1 - p.x0;
    left_to_right = !left_to_right;
  }
  const Vec3& end = out.back();
  from = Vec2(end.x(), end.y());
}

double cell_distance(const Cell& c, const Vec2& from) {
  double d = std::numeric_limits<double>::infinity();
  for (const Piece* p : {&c.pieces.front(), &c.pieces.back()})
    d = std::min({d, (Vec2(p->x0, p->y) - from).norm(), (Vec2(p->x1, p->y) - from).norm()});
  return d;
}

}  // namespace

ScanPlan plan_raster(const std::vector<Vec3>& region_W, double spacing, double angle) {
  if (!std::isfinite(angle)) throw std::invalid_argument("scan plan: the line direction is not finite");
  // Plan in a frame whose x is the line direction, then turn back.
  const double c = std::cos(angle), s = std::sin(angle);
  std::vector<Vec3> turned;
  turned.reserve(region_W.size());
  for (const Vec3& p : region_W) turned.emplace_back(c * p.x() + s * p.y(), -s * p.x() + c * p.y(), p.z());
  ScanPlan plan = plan_raster(turned, spacing);
  for (Vec3& p : plan.points) p = Vec3(c * p.x() - s * p.y(), s * p.x() + c * p.y(), 0.0);
  return plan;
}

double shortest_raster_angle(const std::vector<Vec3>& region_W, double spacing, double* length) {
  plan_raster(region_W, spacing);  // throws for a bad region, naming the point
  struct Data {
    const std::vector<Vec3>* region;
    double spacing;
  } data{&region_W, spacing};
  auto objective = [](unsigned, const double* x, double*, void* d) -> double {
    const auto* dd = static_cast<const Data*>(d);
    try {
      return plan_raster(*dd->region, dd->spacing, x[0]).length;
    } catch (const std::exception&) {
      return HUGE_VAL;  // a degenerate angle (too many lines): not a candidate
    }
  };
  nlopt_opt opt = nlopt_create(NLOPT_GN_DIRECT_L, 1);
  if (opt == nullptr) throw std::runtime_error("scan plan: NLopt could not start");
  const double lb = 0, ub = M_PI;
  nlopt_set_lower_bounds(opt, &lb);
  nlopt_set_upper_bounds(opt, &ub);
  nlopt_set_min_objective(opt, objective, &data);
  nlopt_set_maxeval(opt, 400);
  nlopt_set_xtol_abs1(opt, 1e-3);  // 0.06 degrees
  double x = 0, best = 0;
  const nlopt_result rc = nlopt_optimize(opt, &x, &best);
  nlopt_destroy(opt);
  // The robot's own x is the paper's choice: keep it unless the search
  // found a shorter path (DIRECT samples the middle of the interval first).
  const double along_x = plan_raster(region_W, spacing).length;
  if (rc < 0 || !(best < along_x)) {
    x = 0;
    best = along_x;
  }
  if (length != nullptr) *length = best;
  return x;
}

ScanPlan plan_raster(const std::vector<Vec3>& region_W, double spacing) {
  if (!(std::isfinite(spacing) && spacing > 0))
    throw std::invalid_argument("scan plan: spacing must be a finite length > 0 m, got " +
                                std::to_string(spacing));
  if (region_W.size() < 3)
    throw std::invalid_argument("scan region: needs a start point and at least 2 via points, got " +
                                std::to_string(region_W.size()) + " point(s)");
  std::vector<Vec2> poly;
  for (std::size_t i = 0; i < region_W.size(); ++i) {
    if (!region_W[i].allFinite())
      throw std::invalid_argument("scan region: " + point_name(i) + " is not finite");
    const Vec2 q(region_W[i].x(), region_W[i].y());
    if (!poly.empty() && q == poly.back()) continue;  // a repeated click
    poly.push_back(q);
  }
  if (poly.size() > 2 && poly.front() == poly.back()) poly.pop_back();  // closed by hand
  if (poly.size() < 3)
    throw std::invalid_argument("scan region: fewer than 3 distinct points");
  check_polygon(poly);

  double y_min = poly[0].y(), y_max = poly[0].y();
  for (const Vec2& q : poly) {
    y_min = std::min(y_min, q.y());
    y_max = std::max(y_max, q.y());
  }
  // Even lines across the extent, at most `spacing` apart, the outer ones
  // half a pitch in.
  const double extent = y_max - y_min;
  const auto count = static_cast<std::size_t>(std::max(1.0, std::ceil(extent / spacing - 1e-9)));
  if (count > 100000)
    throw std::invalid_argument("scan plan: spacing " + std::to_string(spacing) +
                                " m gives more than 100000 lines over the region");
  const double pitch = extent / static_cast<double>(count);
  std::vector<std::vector<Piece>> lines;
  for (std::size_t k = 0; k < count; ++k) {
    auto pieces = cut(poly, y_min + (static_cast<double>(k) + 0.5) * pitch);
    if (!pieces.empty()) lines.push_back(std::move(pieces));
  }
  std::vector<Cell> cells = decompose(lines);

  ScanPlan plan;
  plan.cells = cells.size();
  for (const Cell& c : cells) plan.lines += c.pieces.size();
  Vec2 at = poly[0];
  plan.points.emplace_back(at.x(), at.y(), 0.0);
  std::vector<bool> done(cells.size(), false);
  for (std::size_t visited = 0; visited < cells.size(); ++visited) {
    std::size_t next = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (done[c]) continue;
      const double d = cell_distance(cells[c], at);
      if (d < best) {
        best = d;
        next = c;
      }
    }
    done[next] = true;
    raster_cell(cells[next], at, plan.points, plan.coverage_length);
  }
  for (std::size_t i = 1; i < plan.points.size(); ++i)
    plan.length += (plan.points[i] - plan.points[i - 1]).norm();
  return plan;
}

}  // namespace vfix::explore
