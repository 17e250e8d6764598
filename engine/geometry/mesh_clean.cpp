// The one CGAL use of the mesh code: its exact collinearity predicate, so
// that "zero area" means exactly zero, not below a scale-dependent epsilon.
// Orientation is our own breadth-first walk rather than
// CGAL::Polygon_mesh_processing::orient_polygon_soup: that function
// duplicates non-manifold vertices and edges to make the soup a manifold
// (changing the vertex count the report is about), and the walk needs only
// the sorted half-edges the report already builds. Closed surfaces are then
// turned to bound a volume, as orient_to_bound_a_volume does: the nesting
// depth of each (by winding number) decides outward or inward.
#include "geometry/mesh_clean.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace vfix::geometry {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  return CGAL::collinear(Kernel::Point_3(a.x(), a.y(), a.z()), Kernel::Point_3(b.x(), b.y(), b.z()),
                         Kernel::Point_3(c.x(), c.y(), c.z()));
}

bool lex_less(const Vec3& a, const Vec3& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}

// Exact welding: sort, then each run of equal points maps to its first.
std::size_t weld(TriangleMesh& m) {
  const std::size_t n = m.vertices.size();
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const Vec3 &p = m.vertices[a], &q = m.vertices[b];
    return lex_less(p, q) || (p == q && a < b);
  });
  std::vector<uint32_t> remap(n);
  std::size_t merged = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    // -0.0 == 0.0: the same point, merged.
    while (j < n && m.vertices[order[j]] == m.vertices[order[i]]) remap[order[j++]] = order[i];
    merged += j - i - 1;
    i = j;
  }
  for (Triangle& t : m.triangles)
    for (uint32_t& i : t) i = remap[i];
  return merged;
}

// Merges vertices within `tol` of each other (and chains of them), after
// the exact weld: a sweep along x, each vertex compared with those at most
// `tol` further on. Returns the number merged; `complete` false when the
// comparison budget ran out (a tolerance far above the vertex spacing).
std::size_t weld_near(TriangleMesh& m, double tol, bool& complete) {
  const std::size_t n = m.vertices.size();
  std::vector<uint32_t> order(n), parent(n);
  std::iota(order.begin(), order.end(), 0u);
  std::iota(parent.begin(), parent.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return m.vertices[a].x() != m.vertices[b].x() ? m.vertices[a].x() < m.vertices[b].x() : a < b;
  });
  const auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  constexpr std::size_t kBudget = 200'000'000;
  std::size_t compared = 0;
  complete = true;
  const double tol2 = tol * tol;
  for (std::size_t i = 0; i < n && complete; ++i) {
    const Vec3& p = m.vertices[order[i]];
    for (std::size_t j = i + 1; j < n && m.vertices[order[j]].x() - p.x() <= tol; ++j) {
      if (++compared > kBudget) {
        complete = false;
        break;
      }
      if ((m.vertices[order[j]] - p).squaredNorm() > tol2) continue;
      const uint32_t a = find(order[i]), b = find(order[j]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::size_t merged = 0;
  for (std::size_t v = 0; v < n; ++v) merged += find(static_cast<uint32_t>(v)) != v;
  for (Triangle& t : m.triangles)
    for (uint32_t& i : t) i = find(i);
  return merged;
}

template <class Keep>
void filter_triangles(TriangleMesh& m, Keep keep) {
  const bool annotated = m.triangle_stiffness.size() == m.triangles.size();
  std::size_t w = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (!keep(t)) continue;
    m.triangles[w] = m.triangles[t];
    if (annotated) m.triangle_stiffness[w] = m.triangle_stiffness[t];
    ++w;
  }
  m.triangles.resize(w);
  if (annotated) m.triangle_stiffness.resize(w);
}

std::size_t drop_degenerate(TriangleMesh& m) {
  const std::size_t before = m.triangles.size();
  filter_triangles(m, [&](std::size_t t) {
    const Triangle& tr = m.triangles[t];
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[0] == tr[2]) return false;
    return !collinear(m.vertices[tr[0]], m.vertices[tr[1]], m.vertices[tr[2]]);
  });
  return before - m.triangles.size();
}

std::size_t drop_duplicates(TriangleMesh& m) {
  const std::size_t n = m.triangles.size();
  std::vector<Triangle> key(n);
  for (std::size_t t = 0; t < n; ++t) {
    key[t] = m.triangles[t];
    std::sort(key[t].begin(), key[t].end());
  }
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](uint32_t a, uint32_t b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
  std::vector<char> keep(n, 1);
  for (std::size_t i = 1; i < n; ++i)
    if (key[order[i]] == key[order[i - 1]]) keep[order[i]] = 0;  // the first one stays
  const std::size_t before = n;
  filter_triangles(m, [&](std::size_t t) { return keep[t] != 0; });
  return before - m.triangles.size();
}

std::size_t drop_unused(TriangleMesh& m) {
  std::vector<uint32_t> remap(m.vertices.size(), UINT32_MAX);
  for (const Triangle& t : m.triangles)
    for (uint32_t i : t) remap[i] = 0;
  uint32_t next = 0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (remap[v] == UINT32_MAX) continue;
    remap[v] = next;
    m.vertices[next++] = m.vertices[v];
  }
  const std::size_t dropped = m.vertices.size() - next;
  m.vertices.resize(next);
  for (Triangle& t : m.triangles)
    for (uint32_t& i : t) i = remap[i];
  return dropped;
}

// Solid angle of triangle abc seen from p (van Oosterom and Strackee 1983).
double solid_angle(const Vec3& p, const Vec3& a0, const Vec3& b0, const Vec3& c0) {
  const Vec3 a = a0 - p, b = b0 - p, c = c0 - p;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return 2.0 * std::atan2(num, den);
}

struct Patch {  // one consistently oriented, edge-connected surface
  std::vector<uint32_t> tris;
  bool closed = true;
  bool orientable = true;
  double six_volume = 0;  // with the walk's orientation applied
  Vec3 lo, hi;
};

class Orienter {
 public:
  explicit Orienter(TriangleMesh& m) : m_(m), nt_(m.triangles.size()) {}

  // Returns the number of triangles flipped; `orientable` false if some
  // surface cannot be oriented.
  std::size_t run(bool& orientable) {
    build_neighbours();
    std::vector<Patch> patches = walk();
    orient_closed(patches);
    std::size_t flipped = 0;
    orientable = true;
    for (const Patch& p : patches) {
      orientable = orientable && p.orientable;
      for (uint32_t t : p.tris) {
        if (!flip_[t]) continue;
        std::swap(m_.triangles[t][1], m_.triangles[t][2]);
        ++flipped;
      }
    }
    return flipped;
  }

 private:
  static constexpr uint32_t kNone = UINT32_MAX;

  // Across each edge used by exactly two triangles: the neighbour, and
  // whether it traverses the edge the same way (so one must flip).
  void build_neighbours() {
    nb_.assign(3 * nt_, kNone);
    same_.assign(3 * nt_, 0);
    open_.assign(nt_, 0);
    std::vector<uint8_t> slots(nt_, 0);
    const std::vector<HalfEdge> e = sorted_half_edges(m_);
    std::vector<uint8_t> on_edge(nt_, 0);
    for (const HalfEdge& h : e) ++on_edge[h.tri];
    for (std::size_t t = 0; t < nt_; ++t)
      if (on_edge[t] < 3) open_[t] = 1;
    for (std::size_t i = 0; i < e.size();) {
      std::size_t j = i;
      while (j < e.size() && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
      if (j - i == 2 && e[i].tri != e[i + 1].tri) {
        const uint32_t a = e[i].tri, b = e[i + 1].tri;
        const uint8_t same = e[i].forward == e[i + 1].forward;
        nb_[3 * a + slots[a]] = b;
        same_[3 * a + slots[a]++] = same;
        nb_[3 * b + slots[b]] = a;
        same_[3 * b + slots[b]++] = same;
      } else {
        for (std::size_t k = i; k < j; ++k) open_[e[k].tri] = 1;  // boundary or non-manifold
      }
      i = j;
    }
  }

  std::vector<Patch> walk() {
    flip_.assign(nt_, 0);
    std::vector<char> seen(nt_, 0);
    std::vector<Patch> patches;
    std::vector<uint32_t> stack;
    for (uint32_t s = 0; s < nt_; ++s) {
      if (seen[s]) continue;
      Patch p;
      seen[s] = 1;
      stack.push_back(s);
      while (!stack.empty()) {
        const uint32_t t = stack.back();
        stack.pop_back();
        p.tris.push_back(t);
        if (open_[t]) p.closed = false;
        for (int k = 0; k < 3; ++k) {
          const uint32_t u = nb_[3 * t + static_cast<uint32_t>(k)];
          if (u == kNone) continue;
          const uint8_t want = flip_[t] ^ same_[3 * t + static_cast<uint32_t>(k)];
          if (!seen[u]) {
            seen[u] = 1;
            flip_[u] = want;
            stack.push_back(u);
          } else if (flip_[u] != want) {
            p.orientable = false;
          }
        }
      }
      measure(p);
      // An open surface has no outside: keep the orientation most of its
      // triangles already have.
      std::size_t flips = 0;
      for (uint32_t t : p.tris) flips += flip_[t];
      if (2 * flips > p.tris.size()) {
        for (uint32_t t : p.tris) flip_[t] ^= 1;
        p.six_volume = -p.six_volume;
      }
      patches.push_back(std::move(p));
    }
    return patches;
  }

  Vec3 corner(uint32_t t, int k, bool flipped) const {
    const Triangle& tr = m_.triangles[t];
    const int idx = flipped && k > 0 ? 3 - k : k;
    return m_.vertices[tr[static_cast<std::size_t>(idx)]];
  }

  void measure(Patch& p) const {
    const Vec3 o = m_.vertices[m_.triangles[p.tris.front()][0]];
    p.lo = p.hi = o;
    for (uint32_t t : p.tris) {
      const Vec3 a = corner(t, 0, flip_[t]) - o, b = corner(t, 1, flip_[t]) - o,
                 c = corner(t, 2, flip_[t]) - o;
      p.six_volume += a.dot(b.cross(c));
      for (const Vec3& v : {a, b, c}) {
        p.lo = p.lo.cwiseMin(v + o);
        p.hi = p.hi.cwiseMax(v + o);
      }
    }
  }

  // Winding number of point q with respect to closed patch p as oriented.
  double winding(const Patch& p, const Vec3& q) const {
    double sum = 0;
    for (uint32_t t : p.tris)
      sum += solid_angle(q, corner(t, 0, flip_[t]), corner(t, 1, flip_[t]), corner(t, 2, flip_[t]));
    return sum / (4.0 * std::numbers::pi);
  }

  // A closed surface inside an odd number of others bounds a cavity and
  // faces inward; otherwise outward. The nesting test costs the product of
  // the sizes of the candidate pairs (their boxes nested), bounded so that
  // a pathological input cannot stall a load.
  void orient_closed(std::vector<Patch>& patches) {
    std::vector<std::size_t> closed;
    for (std::size_t i = 0; i < patches.size(); ++i)
      if (patches[i].closed && patches[i].orientable && patches[i].six_volume != 0) closed.push_back(i);
    constexpr double kBudget = 5e7;  // solid angles, about a second
    double work = 0;
    for (std::size_t i : closed) {
      const Patch& a = patches[i];
      int depth = 0;
      for (std::size_t j : closed) {
        const Patch& b = patches[j];
        if (i == j || (a.lo.array() < b.lo.array()).any() || (a.hi.array() > b.hi.array()).any())
          continue;
        work += static_cast<double>(b.tris.size());
        if (work > kBudget) break;
        const Vec3 q = corner(a.tris.front(), 0, false);
        if (std::abs(winding(b, q)) > 0.5) ++depth;
      }
      const bool want_positive = depth % 2 == 0;
      if ((a.six_volume > 0) != want_positive)
        for (uint32_t t : a.tris) flip_[t] ^= 1;
    }
  }

  TriangleMesh& m_;
  std::size_t nt_;
  std::vector<uint32_t> nb_;
  std::vector<uint8_t> same_, open_, flip_;
};

}  // namespace

void clean(TriangleMesh& mesh, MeshReport& r, const CleanOptions& o) {
  r.cleaned = true;
  if (!mesh.triangle_stiffness.empty() && mesh.triangle_stiffness.size() != mesh.triangles.size()) {
    r.warnings.push_back("per-triangle stiffness has " +
                         std::to_string(mesh.triangle_stiffness.size()) + " values for " +
                         std::to_string(mesh.triangles.size()) + " triangles: dropped");
    mesh.triangle_stiffness.clear();
  }
  const bool indices_ok = std::all_of(mesh.triangles.begin(), mesh.triangles.end(), [&](const Triangle& t) {
    return t[0] < mesh.vertices.size() && t[1] < mesh.vertices.size() && t[2] < mesh.vertices.size();
  });
  if (!indices_ok) {
    r.warnings.push_back("a triangle refers to a vertex that does not exist: not cleaned");
    analyse(mesh, r);
    return;
  }
  const bool finite = std::all_of(mesh.vertices.begin(), mesh.vertices.end(),
                                  [](const Vec3& v) { return v.allFinite(); });
  if (!finite) r.warnings.push_back("non-finite coordinates: vertices not welded, not oriented");
  std::size_t dropped = 0;  // vertices removed, welded ones included
  if (o.weld && finite) {
    r.welded_vertices = weld(mesh);
    if (o.weld_tolerance > 0 && std::isfinite(o.weld_tolerance)) {
      r.weld_tolerance = o.weld_tolerance;
      // Vertices merged exactly are unused now; only the others can merge.
      dropped += drop_unused(mesh);
      bool complete = true;
      r.welded_vertices += weld_near(mesh, o.weld_tolerance, complete);
      if (!complete)
        r.warnings.push_back("welding within the tolerance stopped early: too many vertices "
                             "within it of each other (is the tolerance far above the spacing?)");
    }
  }
  if (o.drop_degenerate && finite) r.degenerate_triangles = drop_degenerate(mesh);
  if (o.drop_duplicates) r.duplicate_triangles = drop_duplicates(mesh);
  if (o.drop_unused || dropped > 0) dropped += drop_unused(mesh);
  r.unused_vertices = dropped - r.welded_vertices;
  if (o.orient && finite && !mesh.triangles.empty()) {
    bool orientable = true;
    r.flipped_triangles = Orienter(mesh).run(orientable);
    r.orientable = orientable;
    r.orientation_changed = r.flipped_triangles > 0;
  }
  analyse(mesh, r);
}

}  // namespace vfix::geometry
