#include "geometry/shape_generators.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace vfix::geometry {

namespace {

// Face `axis`/`sign` of the unit lattice cube {0..n}^3: the other two axes
// (u, v) ordered so that u x v points outward.
struct CubeFace {
  int axis, sign, u, v;
};
constexpr CubeFace kCubeFaces[6] = {
    {0, +1, 1, 2}, {0, -1, 2, 1}, {1, +1, 2, 0}, {1, -1, 0, 2}, {2, +1, 0, 1}, {2, -1, 1, 0}};

}  // namespace

TriangleMesh make_cube(double h, int n) {
  if (n < 1) throw std::invalid_argument("make_cube: n >= 1");
  TriangleMesh m;
  std::map<std::array<int, 3>, uint32_t> index;  // small meshes only
  auto vertex = [&](const std::array<int, 3>& l) {
    auto [it, fresh] = index.try_emplace(l, static_cast<uint32_t>(m.vertices.size()));
    if (fresh) {
      m.vertices.emplace_back(h * (2.0 * l[0] / n - 1), h * (2.0 * l[1] / n - 1), h * (2.0 * l[2] / n - 1));
    }
    return it->second;
  };
  for (const CubeFace& f : kCubeFaces) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        auto at = [&](int a, int b) {
          std::array<int, 3> l{};
          l[f.axis] = f.sign > 0 ? n : 0;
          l[f.u] = a;
          l[f.v] = b;
          return vertex(l);
        };
        const uint32_t p00 = at(i, j), p10 = at(i + 1, j), p11 = at(i + 1, j + 1), p01 = at(i, j + 1);
        m.triangles.push_back({p00, p10, p11});
        m.triangles.push_back({p00, p11, p01});
      }
    }
  }
  return m;
}

TriangleMesh make_icosphere(double radius, int level) {
  if (level < 0) throw std::invalid_argument("make_icosphere: level >= 0");
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> x = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& v : x) v.normalize();
  std::vector<Triangle> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                             {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                             {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                             {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, fresh] = mid.try_emplace(key, static_cast<uint32_t>(x.size()));
      if (fresh) x.push_back((x[a] + x[b]).normalized());
      return it->second;
    };
    std::vector<Triangle> g;
    g.reserve(4 * f.size());
    for (const Triangle& tr : f) {
      const uint32_t a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
      g.push_back({tr[0], a, c});
      g.push_back({tr[1], b, a});
      g.push_back({tr[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  TriangleMesh m;
  m.vertices.reserve(x.size());
  for (const Vec3& v : x) m.vertices.push_back(radius * v);
  m.triangles = std::move(f);
  return m;
}

TriangleMesh make_torus(double R, double r, int nu, int nv) {
  if (!(R > r && r > 0) || nu < 3 || nv < 3) throw std::invalid_argument("make_torus: R > r > 0, nu, nv >= 3");
  TriangleMesh m;
  for (int i = 0; i < nu; ++i) {
    const double u = 2 * std::numbers::pi * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double v = 2 * std::numbers::pi * j / nv;
      m.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                              r * std::sin(v));
    }
  }
  auto id = [&](int i, int j) { return static_cast<uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      // d/du x d/dv points out of the tube: (i, j) -> (i+1, j) -> (i+1, j+1).
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

}  // namespace vfix::geometry
