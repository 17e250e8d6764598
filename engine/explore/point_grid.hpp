// A hash grid over a point set, for the two neighbourhood questions the
// exploration pipeline asks of thousands of points: "is any point within r
// of q?" (cropping a model to the explored region) and "keep points at
// least `spacing` apart" (thinning a scan). Cells of one radius, so each
// question looks at 27 cells.
//
// Thread: [modeler] to build; const queries [any]. Units m.
#pragma once

#include <vfix/frames.hpp>

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

namespace vfix::explore {

class PointGrid {
 public:
  // cell > 0 (m): the radius the queries use. Throws std::invalid_argument
  // otherwise.
  explicit PointGrid(double cell);
  PointGrid(double cell, const std::vector<Vec3>& points);  // inserts them in order
  void insert(const Vec3& p);
  // Some inserted point within `cell` of q.
  bool any_within(const Vec3& q) const;
  // The index (insertion order) of the inserted point nearest to q among
  // those within `cell`, or -1.
  int32_t nearest_within(const Vec3& q) const;
  std::size_t size() const noexcept { return points_.size(); }

 private:
  struct Key {
    int64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const noexcept;
  };
  Key key(const Vec3& p) const noexcept;

  double cell_, inv_;
  std::unordered_map<Key, std::vector<uint32_t>, Hash> cells_;
  std::vector<Vec3> points_;
};

// Indices of a subset of `points` no two closer than `spacing` (> 0, m),
// greedy in input order: the first point of a neighbourhood wins. Non-finite
// points are skipped.
std::vector<uint32_t> thin_points(std::span<const Vec3> points, double spacing);

}  // namespace vfix::explore
