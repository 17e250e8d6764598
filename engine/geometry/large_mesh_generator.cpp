#include "geometry/large_mesh_generator.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace vfix::geometry {

namespace {

struct CubeFace {
  int axis, sign, u, v;  // u x v points outward
};
constexpr CubeFace kFaces[6] = {
    {0, +1, 1, 2}, {0, -1, 2, 1}, {1, +1, 2, 0}, {1, -1, 0, 2}, {2, +1, 0, 1}, {2, -1, 1, 0}};

}  // namespace

double large_mesh_radius(const LargeMeshSpec& s, const Vec3& d) {
  if (s.kind == SurfaceKind::kSmooth) return s.radius;
  const double k = s.bump_frequency;
  return s.radius + s.bump_amplitude * std::sin(k * d.x()) * std::sin(k * d.y() + 0.7) *
                        std::sin(k * d.z() + 1.9);
}

TriangleMesh make_large_mesh(const LargeMeshSpec& s) {
  if (s.target_triangles < 12 || !(s.radius > 0) || !(std::abs(s.bump_amplitude) < 0.5 * s.radius)) {
    throw std::invalid_argument("make_large_mesh: need >= 12 triangles, radius > 0, |bump| < radius / 2");
  }
  const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(s.target_triangles) / 12))));
  TriangleMesh m;
  m.vertices.reserve(6 * static_cast<size_t>(n) * n + 2);
  m.triangles.reserve(12 * static_cast<size_t>(n) * n);
  // Lattice points on the cube's edges belong to two or three faces: only
  // those go through a map; face-interior points are unique by construction.
  std::unordered_map<uint64_t, uint32_t> shared;
  auto place = [&](const std::array<int, 3>& l) {
    // tan warp of the cube coordinate evens out the triangle sizes.
    Vec3 c;
    for (int k = 0; k < 3; ++k) c[k] = std::tan(std::numbers::pi / 4 * (2.0 * l[k] / n - 1));
    const Vec3 d = c.normalized();
    m.vertices.push_back(large_mesh_radius(s, d) * d);
    return static_cast<uint32_t>(m.vertices.size() - 1);
  };
  auto vertex = [&](const std::array<int, 3>& l) {
    int extremes = 0;
    for (int k = 0; k < 3; ++k) extremes += (l[k] == 0 || l[k] == n);
    if (extremes < 2) return place(l);
    const uint64_t key = (static_cast<uint64_t>(l[0]) << 42) | (static_cast<uint64_t>(l[1]) << 21) | l[2];
    auto it = shared.find(key);
    if (it != shared.end()) return it->second;
    const uint32_t id = place(l);
    shared.emplace(key, id);
    return id;
  };
  std::vector<uint32_t> row0(n + 1), row1(n + 1);
  for (const CubeFace& f : kFaces) {
    auto at = [&](int a, int b) {
      std::array<int, 3> l{};
      l[f.axis] = f.sign > 0 ? n : 0;
      l[f.u] = a;
      l[f.v] = b;
      return vertex(l);
    };
    for (int b = 0; b <= n; ++b) row0[b] = at(0, b);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b <= n; ++b) row1[b] = at(a + 1, b);
      for (int b = 0; b < n; ++b) {
        const uint32_t p00 = row0[b], p10 = row1[b], p11 = row1[b + 1], p01 = row0[b + 1];
        // Alternating diagonals: no preferred direction across the mesh.
        if ((a + b) % 2 == 0) {
          m.triangles.push_back({p00, p10, p11});
          m.triangles.push_back({p00, p11, p01});
        } else {
          m.triangles.push_back({p00, p10, p01});
          m.triangles.push_back({p10, p11, p01});
        }
      }
      std::swap(row0, row1);
    }
  }
  return m;
}

}  // namespace vfix::geometry
