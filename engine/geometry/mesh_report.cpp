#include "geometry/mesh_report.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/json_writer.hpp"
#include "core/units.hpp"

namespace vfix::geometry {

namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];  // path halving
      x = parent_[x];
    }
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<uint32_t> parent_;
};

bool has_repeated_corner(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

uint32_t corner_of(const Triangle& t, uint32_t tri, uint32_t v) {
  const uint32_t k = t[0] == v ? 0u : (t[1] == v ? 1u : 2u);
  return 3 * tri + k;
}

std::string count(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// Appends rather than operator+, which trips g++ 12's -Wrestrict false positive.
std::string vec(const Vec3& v) {
  std::string s = "(";
  s.append(num(v.x())).append(", ").append(num(v.y())).append(", ").append(num(v.z())).append(")");
  return s;
}

}  // namespace

std::vector<HalfEdge> sorted_half_edges(const TriangleMesh& mesh) {
  std::vector<HalfEdge> e;
  e.reserve(3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tr = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = tr[static_cast<std::size_t>(k)], b = tr[static_cast<std::size_t>((k + 1) % 3)];
      if (a == b) continue;
      e.push_back({std::min(a, b), std::max(a, b), static_cast<uint32_t>(t), a < b});
    }
  }
  std::sort(e.begin(), e.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.tri < y.tri);
  });
  return e;
}

void analyse(const TriangleMesh& mesh, MeshReport& r) {
  const std::size_t nv = mesh.vertices.size(), nt = mesh.triangles.size();
  r.vertices = nv;
  r.triangles = nt;
  r.boundary_edges = r.non_manifold_edges = r.inconsistent_edges = 0;
  r.non_manifold_vertices = r.components = r.closed_components = 0;
  r.closed = false;
  r.area = 0;
  r.volume.reset();
  r.bbox_min = r.bbox_max = Vec3::Zero();

  // Analysis of a mesh with dangling indices would read out of bounds.
  for (const Triangle& t : mesh.triangles)
    for (uint32_t i : t)
      if (i >= nv) {
        r.warnings.push_back("a triangle refers to vertex " + std::to_string(i) +
                             ", which does not exist: not analysed");
        return;
      }

  if (nv > 0) {
    r.bbox_min = r.bbox_max = mesh.vertices[0];
    for (const Vec3& v : mesh.vertices) {
      r.bbox_min = r.bbox_min.cwiseMin(v);
      r.bbox_max = r.bbox_max.cwiseMax(v);
    }
  }
  // Volume by the divergence theorem, relative to a point of the mesh to
  // keep the determinants small.
  const Vec3 o = nv > 0 ? mesh.vertices[0] : Vec3::Zero();
  double six_volume = 0;
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o, b = mesh.vertices[t[1]] - o, c = mesh.vertices[t[2]] - o;
    r.area += 0.5 * (b - a).cross(c - a).norm();
    six_volume += a.dot(b.cross(c));
  }

  // Components through shared vertices.
  UnionFind vuf(nv);
  std::vector<char> used(nv, 0);
  for (const Triangle& t : mesh.triangles) {
    vuf.unite(t[0], t[1]);
    vuf.unite(t[1], t[2]);
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  std::vector<char> bad_component(nv, 0);

  // Edges; and fans around vertices: corners (triangle, vertex) joined
  // across the manifold edges at that vertex. A vertex whose corners form
  // more than one group has several fans: non-manifold.
  const std::vector<HalfEdge> e = sorted_half_edges(mesh);
  UnionFind cuf(3 * nt);
  for (std::size_t i = 0; i < e.size();) {
    std::size_t j = i;
    while (j < e.size() && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
    const std::size_t n = j - i;
    bool good = false;
    if (n == 1) {
      ++r.boundary_edges;
    } else if (n > 2) {
      ++r.non_manifold_edges;
    } else if (e[i].forward == e[i + 1].forward) {
      ++r.inconsistent_edges;
    } else {
      good = true;
    }
    if (n == 2 && e[i].tri != e[i + 1].tri) {
      const uint32_t t1 = e[i].tri, t2 = e[i + 1].tri;
      for (uint32_t v : {e[i].lo, e[i].hi})
        cuf.unite(corner_of(mesh.triangles[t1], t1, v), corner_of(mesh.triangles[t2], t2, v));
    }
    if (!good) bad_component[vuf.find(e[i].lo)] = 1;
    i = j;
  }
  std::vector<uint32_t> fans(nv, 0);
  for (uint32_t t = 0; t < nt; ++t) {
    const Triangle& tr = mesh.triangles[t];
    if (has_repeated_corner(tr)) {
      bad_component[vuf.find(tr[0])] = 1;
      continue;
    }
    for (uint32_t k = 0; k < 3; ++k)
      if (cuf.find(3 * t + k) == 3 * t + k) ++fans[tr[k]];
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (fans[v] > 1) ++r.non_manifold_vertices;
    if (used[v] && vuf.find(static_cast<uint32_t>(v)) == v) {
      ++r.components;
      if (!bad_component[v]) ++r.closed_components;
    }
  }
  r.closed = nt > 0 && r.closed_components == r.components;
  if (r.closed) r.volume = six_volume / 6.0;

  if (r.boundary_edges > 0)
    r.warnings.push_back("open: " + count(r.boundary_edges, "boundary edge", "boundary edges") +
                         " (a hole or a sheet); inside and outside are not defined there");
  if (r.non_manifold_edges > 0)
    r.warnings.push_back("non-manifold: " + count(r.non_manifold_edges, "edge", "edges") +
                         " shared by three or more triangles");
  if (r.non_manifold_vertices > 0)
    r.warnings.push_back("non-manifold: " + count(r.non_manifold_vertices, "vertex", "vertices") +
                         " where separate fans of triangles meet");
  if (r.inconsistent_edges > 0)
    r.warnings.push_back("inconsistent orientation: " +
                         count(r.inconsistent_edges, "edge", "edges") +
                         " traversed the same way by both of their triangles");
  if (!r.orientable)
    r.warnings.push_back("not orientable: a surface like a Moebius strip cannot be given one side");
  if (r.volume && *r.volume < 0)
    r.warnings.push_back("closed but inward-facing: the enclosed volume is negative");
}

MeshReport analyse(const TriangleMesh& mesh) {
  MeshReport r;
  analyse(mesh, r);
  return r;
}

std::string format_report_text(const MeshReport& r) {
  std::string s;
  const auto line = [&s](const char* label, const std::string& text) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%-11s", label);
    s += buf;
    s += text;
    s += '\n';
  };
  if (!r.file.empty()) line("file", r.file);
  line("format", r.format + ", units " + r.units +
                     (r.units_assumed ? " (assumed: the file does not say; give --units)" : ""));
  std::string read = count(r.vertices_in, "vertex", "vertices") + ", " +
                     count(r.triangles_in, "triangle", "triangles");
  if (r.polygons_triangulated > 0)
    read += " (" + count(r.polygons_triangulated, "polygon", "polygons") + " fan-triangulated)";
  line("read", read);
  if (r.cleaned) {
    const std::string within =
        r.weld_tolerance > 0 ? " (within " + num(r.weld_tolerance) + " m)" : std::string();
    line("cleaned", std::to_string(r.welded_vertices) + " welded" + within + ", " +
                        std::to_string(r.unused_vertices) + " unused vertices dropped; " +
                        std::to_string(r.degenerate_triangles) + " degenerate, " +
                        std::to_string(r.duplicate_triangles) + " duplicate triangles dropped; " +
                        std::to_string(r.flipped_triangles) + " flipped");
  }
  line("result", count(r.vertices, "vertex", "vertices") + ", " +
                     count(r.triangles, "triangle", "triangles") + ", " +
                     count(r.components, "component", "components") + " (" +
                     std::to_string(r.closed_components) + " closed)");
  line("edges", std::to_string(r.boundary_edges) + " boundary, " +
                    std::to_string(r.non_manifold_edges) + " non-manifold, " +
                    std::to_string(r.inconsistent_edges) + " inconsistently oriented");
  line("vertices", std::to_string(r.non_manifold_vertices) + " non-manifold");
  line("closed", r.closed ? "yes" : "no");
  line("oriented", std::string(r.orientable ? "consistently" : "not orientable") +
                       (r.orientation_changed ? " (orientation changed)" : ""));
  const Vec3 size = r.bbox_max - r.bbox_min;
  line("box", vec(r.bbox_min) + " to " + vec(r.bbox_max) + " m, size " + num(size.x()) + " x " +
                  num(size.y()) + " x " + num(size.z()) + " m");
  line("area", num(r.area) + " m^2");
  line("volume", r.volume ? num(*r.volume) + " m^3" : std::string("- (not closed)"));
  for (const std::string& w : r.warnings) s += "warning: " + w + "\n";
  return s;
}

void write_report_json(JsonWriter& w, const MeshReport& r) {
  const auto vec3 = [&w](std::string_view k, const Vec3& v) {
    w.key(k).begin_array().value(v.x()).value(v.y()).value(v.z()).end_array();
  };
  const auto n = [](std::size_t x) { return static_cast<uint64_t>(x); };
  w.begin_object();
  w.field("file", r.file).field("format", r.format).field("units", r.units);
  w.field("units_assumed", r.units_assumed);
  w.key("input").begin_object();
  w.field("vertices", n(r.vertices_in)).field("triangles", n(r.triangles_in));
  w.field("polygons_triangulated", n(r.polygons_triangulated));
  w.end_object();
  w.key("cleaning").begin_object();
  w.field("cleaned", r.cleaned).field("welded_vertices", n(r.welded_vertices));
  w.field("weld_tolerance_m", r.weld_tolerance);
  w.field("unused_vertices", n(r.unused_vertices));
  w.field("degenerate_triangles", n(r.degenerate_triangles));
  w.field("duplicate_triangles", n(r.duplicate_triangles));
  w.field("flipped_triangles", n(r.flipped_triangles));
  w.field("orientation_changed", r.orientation_changed);
  w.end_object();
  w.field("vertices", n(r.vertices)).field("triangles", n(r.triangles));
  w.field("boundary_edges", n(r.boundary_edges)).field("non_manifold_edges", n(r.non_manifold_edges));
  w.field("inconsistent_edges", n(r.inconsistent_edges));
  w.field("non_manifold_vertices", n(r.non_manifold_vertices));
  w.field("components", n(r.components)).field("closed_components", n(r.closed_components));
  w.field("orientable", r.orientable).field("closed", r.closed);
  w.key("bbox_m").begin_object();
  vec3("min", r.bbox_min);
  vec3("max", r.bbox_max);
  w.end_object();
  w.field("area_m2", r.area);
  w.key("volume_m3");
  if (r.volume) w.value(*r.volume);
  else w.null();
  w.key("warnings").begin_array();
  for (const std::string& s : r.warnings) w.value(s);
  w.end_array();
  w.end_object();
}

}  // namespace vfix::geometry
