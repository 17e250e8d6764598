// Adjacency of a triangle mesh: unique undirected edges, the faces on each
// edge and around each vertex, and the neighbour across each manifold edge.
// The pseudonormals and the coherent query's walk are built on it.
// [main/modeler] to build; immutable and [thread-safe] to read afterwards.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "geometry/mesh.hpp"

namespace vfix::geometry {

inline constexpr uint32_t kNoNeighbor = UINT32_MAX;

struct MeshTopology {
  // Edge e joins edge_vertices[e][0] < edge_vertices[e][1].
  std::vector<std::array<uint32_t, 2>> edge_vertices;
  // Edge id of triangle t's edge i = (v_i, v_(i+1)%3).
  std::vector<std::array<uint32_t, 3>> triangle_edges;
  // The triangle across edge i when exactly two faces share that edge,
  // else kNoNeighbor (boundary or non-manifold edge).
  std::vector<std::array<uint32_t, 3>> neighbors;
  // CSR lists: faces of edge e are edge_faces[edge_face_offsets[e] ..
  // edge_face_offsets[e+1]), faces of vertex v likewise.
  std::vector<uint32_t> edge_face_offsets, edge_faces;
  std::vector<uint32_t> vertex_face_offsets, vertex_faces;

  size_t boundary_edges = 0;     // one face
  size_t nonmanifold_edges = 0;  // three or more faces
  // Every two-face edge is walked once in each direction by its faces.
  bool consistently_oriented = true;

  bool closed_manifold() const noexcept { return boundary_edges == 0 && nonmanifold_edges == 0; }

  std::span<const uint32_t> faces_of_edge(uint32_t e) const noexcept {
    return {edge_faces.data() + edge_face_offsets[e], edge_faces.data() + edge_face_offsets[e + 1]};
  }
  std::span<const uint32_t> faces_of_vertex(uint32_t v) const noexcept {
    return {vertex_faces.data() + vertex_face_offsets[v],
            vertex_faces.data() + vertex_face_offsets[v + 1]};
  }
};

// Indices must be in range (the caller checks). Degenerate triangles (a
// repeated vertex) are kept; their collapsed edges join a vertex to itself.
MeshTopology build_topology(size_t vertex_count, const std::vector<Triangle>& triangles);

}  // namespace vfix::geometry
