// What a loaded mesh is: counts before and after cleaning, what cleaning did,
// its topology (boundary, non-manifold edges and vertices, components,
// closedness) and its measures (box, area, volume). An open or non-manifold
// mesh still loads; the report carries a warning for it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/mesh.hpp"

namespace vfix {
class JsonWriter;
}

namespace vfix::geometry {

struct MeshReport {
  std::string file;
  std::string format;
  std::string units = "m";    // the file's unit
  bool units_assumed = true;  // the caller did not say

  // As read, after fan triangulation of polygons.
  std::size_t vertices_in = 0;
  std::size_t triangles_in = 0;
  std::size_t polygons_triangulated = 0;  // faces with more than 3 corners

  // What clean() did.
  bool cleaned = false;
  std::size_t welded_vertices = 0;       // merged into an identical (or near) one
  double weld_tolerance = 0;             // m; 0: exact equality
  std::size_t unused_vertices = 0;       // referenced by no triangle, dropped
  std::size_t degenerate_triangles = 0;  // repeated corner or zero area, dropped
  std::size_t duplicate_triangles = 0;   // same corners as an earlier one, dropped
  std::size_t flipped_triangles = 0;     // reversed to orient consistently/outward
  bool orientation_changed = false;

  // The result.
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  std::size_t boundary_edges = 0;      // used by one triangle
  std::size_t non_manifold_edges = 0;  // used by three or more
  std::size_t inconsistent_edges = 0;  // two triangles traversing it the same way
  std::size_t non_manifold_vertices = 0;  // more than one fan of triangles around it
  std::size_t components = 0;          // connected through shared vertices
  std::size_t closed_components = 0;
  bool orientable = true;  // false: some component cannot be oriented (Moebius)
  // Every edge shared by exactly two consistently oriented triangles.
  bool closed = false;
  Vec3 bbox_min = Vec3::Zero();  // m
  Vec3 bbox_max = Vec3::Zero();  // m
  double area = 0;               // m^2
  std::optional<double> volume;  // m^3, when closed

  std::vector<std::string> warnings;
};

// Topology and measures of `mesh` as it is (no cleaning); fills the result
// fields and the topology warnings, leaves the rest of `report` alone.
void analyse(const TriangleMesh& mesh, MeshReport& report);
MeshReport analyse(const TriangleMesh& mesh);

// One undirected edge of a mesh and the triangles using it, from sorted
// half-edges; shared by the report and the orientation in clean().
struct HalfEdge {
  uint32_t lo, hi;   // vertex indices, lo < hi
  uint32_t tri;
  bool forward;      // the triangle traverses lo -> hi
};
// Every non-degenerate edge of every triangle, sorted by (lo, hi) so that
// the users of one edge are adjacent.
std::vector<HalfEdge> sorted_half_edges(const TriangleMesh& mesh);

// A human-readable report, one fact per line, warnings last.
std::string format_report_text(const MeshReport& report);
// The report as one JSON object.
void write_report_json(JsonWriter& w, const MeshReport& report);

}  // namespace vfix::geometry
