#include "geometry/cgal_aabb_closest.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>

#include <numeric>
#include <vector>

namespace vfix::geometry {

namespace {

using K = CGAL::Simple_cartesian<double>;

// A triangle of the ClosestMesh by index: 16 bytes per primitive, the
// geometry read from the mesh's corner array on demand.
class TrianglePrimitive {
 public:
  using Id = uint32_t;
  using Point = K::Point_3;
  using Datum = K::Triangle_3;

  TrianglePrimitive() = default;
  TrianglePrimitive(std::vector<uint32_t>::const_iterator it, const ClosestMesh* m) : mesh_(m), id_(*it) {}

  Datum datum() const {
    const auto& c = mesh_->corners(id_);
    return {point(c.v[0]), point(c.v[1]), point(c.v[2])};
  }
  Point reference_point() const { return point(mesh_->corners(id_).v[0]); }
  Id id() const { return id_; }

 private:
  static Point point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
  const ClosestMesh* mesh_ = nullptr;
  uint32_t id_ = 0;
};

using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, TrianglePrimitive>>;

}  // namespace

struct CgalAabbClosest::Impl {
  Tree tree;
};

CgalAabbClosest::CgalAabbClosest(std::shared_ptr<const ClosestMesh> mesh)
    : mesh_(std::move(mesh)), impl_(std::make_unique<Impl>()) {
  if (mesh_->empty()) return;
  std::vector<uint32_t> ids(mesh_->triangle_count());
  std::iota(ids.begin(), ids.end(), 0u);
  impl_->tree.insert(ids.cbegin(), ids.cend(), mesh_.get());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

CgalAabbClosest::~CgalAabbClosest() = default;

ClosestPoint CgalAabbClosest::find(const Vec3& p) const noexcept {
  if (mesh_->empty() || !query_in_range(p)) return {};
  const auto hit = impl_->tree.closest_point_and_primitive(K::Point_3(p.x(), p.y(), p.z()));
  const uint32_t t = hit.second;
  return mesh_->finish(p, t, mesh_->test(t, p));
}

}  // namespace vfix::geometry
