#include "geometry/mesh_topology.hpp"

#include <algorithm>
#include <utility>

namespace vfix::geometry {

namespace {

// Faces around each vertex, by counting sort: linear time, and the
// per-vertex edge pass below then needs only tiny local sorts instead of
// one global sort of 3T half-edges.
void build_vertex_faces(size_t vertex_count, const std::vector<Triangle>& tris, MeshTopology& m) {
  m.vertex_face_offsets.assign(vertex_count + 1, 0);
  auto corners = [&](const Triangle& t, auto&& f) {
    for (int i = 0; i < 3; ++i) {
      // A degenerate triangle lists a repeated vertex once.
      if ((i >= 1 && t[i] == t[0]) || (i == 2 && t[2] == t[1])) continue;
      f(t[i]);
    }
  };
  for (const Triangle& t : tris) corners(t, [&](uint32_t v) { ++m.vertex_face_offsets[v + 1]; });
  for (size_t v = 0; v < vertex_count; ++v) m.vertex_face_offsets[v + 1] += m.vertex_face_offsets[v];
  m.vertex_faces.resize(m.vertex_face_offsets[vertex_count]);
  std::vector<uint32_t> fill(m.vertex_face_offsets.begin(), m.vertex_face_offsets.end() - 1);
  for (uint32_t f = 0; f < tris.size(); ++f) {
    corners(tris[f], [&](uint32_t v) { m.vertex_faces[fill[v]++] = f; });
  }
}

}  // namespace

MeshTopology build_topology(size_t vertex_count, const std::vector<Triangle>& tris) {
  MeshTopology m;
  build_vertex_faces(vertex_count, tris, m);
  m.triangle_edges.assign(tris.size(), {kNoNeighbor, kNoNeighbor, kNoNeighbor});
  m.neighbors.assign(tris.size(), {kNoNeighbor, kNoNeighbor, kNoNeighbor});
  m.edge_face_offsets.push_back(0);

  // Edges by their lower vertex: edge ids come out sorted by (lo, hi).
  struct Use {
    uint32_t hi;
    uint32_t half_edge;  // 3 * face + i
  };
  std::vector<Use> uses;
  for (uint32_t v = 0; v < vertex_count; ++v) {
    uses.clear();
    for (uint32_t f : m.faces_of_vertex(v)) {
      const Triangle& t = tris[f];
      for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t a = t[i], b = t[(i + 1) % 3];
        if (std::min(a, b) == v) uses.push_back({std::max(a, b), 3 * f + i});
      }
    }
    std::sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) {
      return x.hi != y.hi ? x.hi < y.hi : x.half_edge < y.half_edge;
    });
    for (size_t s = 0; s < uses.size();) {
      size_t e = s;
      while (e < uses.size() && uses[e].hi == uses[s].hi) ++e;
      const auto id = static_cast<uint32_t>(m.edge_vertices.size());
      m.edge_vertices.push_back({v, uses[s].hi});
      for (size_t k = s; k < e; ++k) {
        const uint32_t f = uses[k].half_edge / 3, i = uses[k].half_edge % 3;
        m.triangle_edges[f][i] = id;
        m.edge_faces.push_back(f);
      }
      m.edge_face_offsets.push_back(static_cast<uint32_t>(m.edge_faces.size()));
      const size_t n = e - s;
      if (n == 1) {
        ++m.boundary_edges;
      } else if (n == 2) {
        const uint32_t h0 = uses[s].half_edge, h1 = uses[s + 1].half_edge;
        const uint32_t f0 = h0 / 3, i0 = h0 % 3, f1 = h1 / 3, i1 = h1 % 3;
        m.neighbors[f0][i0] = f1;
        m.neighbors[f1][i1] = f0;
        // Consistent orientation: the two faces run the edge in opposite directions.
        const bool up0 = tris[f0][i0] < tris[f0][(i0 + 1) % 3];
        const bool up1 = tris[f1][i1] < tris[f1][(i1 + 1) % 3];
        if (up0 == up1) m.consistently_oriented = false;
      } else {
        ++m.nonmanifold_edges;
      }
      s = e;
    }
  }
  return m;
}

}  // namespace vfix::geometry
