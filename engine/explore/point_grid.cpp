#include "explore/point_grid.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vfix::explore {

PointGrid::PointGrid(double cell) : cell_(cell), inv_(1.0 / cell) {
  if (!(std::isfinite(cell) && cell > 0))
    throw std::invalid_argument("point grid: the cell must be a finite length > 0 m, got " +
                                std::to_string(cell));
}

std::size_t PointGrid::Hash::operator()(const Key& k) const noexcept {
  return static_cast<std::size_t>((k.x * 73856093LL) ^ (k.y * 19349663LL) ^ (k.z * 83492791LL));
}

PointGrid::Key PointGrid::key(const Vec3& p) const noexcept {
  return Key{static_cast<int64_t>(std::floor(p.x() * inv_)),
             static_cast<int64_t>(std::floor(p.y() * inv_)),
             static_cast<int64_t>(std::floor(p.z() * inv_))};
}

PointGrid::PointGrid(double cell, const std::vector<Vec3>& points) : PointGrid(cell) {
  for (const Vec3& p : points) insert(p);
}

int32_t PointGrid::nearest_within(const Vec3& q) const {
  if (!q.allFinite()) return -1;
  const Key k = key(q);
  double best = cell_ * cell_;
  int32_t found = -1;
  for (int64_t dx = -1; dx <= 1; ++dx)
    for (int64_t dy = -1; dy <= 1; ++dy)
      for (int64_t dz = -1; dz <= 1; ++dz) {
        const auto it = cells_.find(Key{k.x + dx, k.y + dy, k.z + dz});
        if (it == cells_.end()) continue;
        for (uint32_t i : it->second) {
          const double d2 = (points_[i] - q).squaredNorm();
          if (d2 < best) {
            best = d2;
            found = static_cast<int32_t>(i);
          }
        }
      }
  return found;
}

void PointGrid::insert(const Vec3& p) {
  cells_[key(p)].push_back(static_cast<uint32_t>(points_.size()));
  points_.push_back(p);
}

bool PointGrid::any_within(const Vec3& q) const {
  if (!q.allFinite()) return false;
  const Key k = key(q);
  const double r2 = cell_ * cell_;
  for (int64_t dx = -1; dx <= 1; ++dx)
    for (int64_t dy = -1; dy <= 1; ++dy)
      for (int64_t dz = -1; dz <= 1; ++dz) {
        const auto it = cells_.find(Key{k.x + dx, k.y + dy, k.z + dz});
        if (it == cells_.end()) continue;
        for (uint32_t i : it->second)
          if ((points_[i] - q).squaredNorm() < r2) return true;
      }
  return false;
}

std::vector<uint32_t> thin_points(std::span<const Vec3> points, double spacing) {
  PointGrid grid(spacing);
  std::vector<uint32_t> kept;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!p.allFinite() || grid.any_within(p)) continue;
    grid.insert(p);
    kept.push_back(static_cast<uint32_t>(i));
  }
  return kept;
}

}  // namespace vfix::explore
