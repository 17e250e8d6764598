#include "geometry/coherent_walk.hpp"

namespace vfix::geometry {

double mean_edge_length(const ClosestMesh& m) noexcept {
  const auto& e = m.topology().edge_vertices;
  if (e.empty()) return 0;
  double s = 0;
  for (const auto& v : e) s += (m.vertices()[v[0]] - m.vertices()[v[1]]).norm();
  return s / static_cast<double>(e.size());
}

}  // namespace vfix::geometry
