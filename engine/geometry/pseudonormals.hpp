// Angle-weighted pseudonormals (Baerentzen & Aanaes, "Signed distance
// computation using the angle weighted pseudonormal", IEEE TVCG 2005): with
// them, sign((q - c) . n) is the side of q exactly, for the closest point c
// on a face, an edge or a vertex of a closed, consistently oriented mesh.
//
// - face: its unit normal, (b - a) x (c - a) normalised (outward for
//   counter-clockwise triangles seen from outside).
// - edge: the normalised sum of the normals of the faces on it.
// - vertex: the normalised sum over incident faces of (angle at the vertex) *
//   (face normal).
//
// Open and non-manifold meshes, decided as follows (tested):
// - a boundary edge (one face) takes that face's normal: the side is the
//   side of its face's plane, as if the surface went on flat;
// - a non-manifold edge (three or more faces) takes the normalised sum of
//   all its faces: the majority side;
// - a boundary vertex takes the same angle-weighted sum of the faces it has;
// - where a sum vanishes (faces that cancel, or only degenerate faces),
//   the pseudonormal is zero and the query uses the face normal of the
//   triangle it landed on instead (ClosestMesh::finish);
// - a degenerate (zero-area) face has a zero normal and adds nothing.
// On an inconsistently oriented mesh the sign is not meaningful; the
// topology reports it (MeshTopology::consistently_oriented).
// [main/modeler] to compute.
#pragma once

#include <vector>

#include "geometry/mesh.hpp"
#include "geometry/mesh_topology.hpp"

namespace vfix::geometry {

struct Pseudonormals {
  std::vector<Vec3> face;    // per triangle
  std::vector<Vec3> edge;    // per MeshTopology edge
  std::vector<Vec3> vertex;  // per vertex
};

Pseudonormals compute_pseudonormals(const std::vector<Vec3>& vertices,
                                    const std::vector<Triangle>& triangles,
                                    const MeshTopology& topology);

}  // namespace vfix::geometry
