// Repairing a mesh as loaded: weld identical vertices, drop degenerate and
// duplicate triangles, drop unused vertices, orient consistently and
// outward. Then analyse() the result into the report.
//
// Welding is by exact equality of coordinates (after the unit conversion,
// which maps equal inputs to equal outputs). Formats that repeat a vertex
// per triangle (STL) repeat its exact bits, so equality recovers the shared
// vertices; a tolerance would instead merge distinct nearby vertices of
// fine features, make the result depend on the unit and the tolerance, and
// is not transitive (a~b, b~c, a!~c), so which vertices merge would depend
// on their order. A mesh that needs snapping is broken in a way a loader
// should show (boundary edges in the report), not hide. For files known to
// be written with rounding (a ring of near-equal vertices at a pole), an
// explicit `weld_tolerance` also merges vertices within that distance, by
// transitive closure (so the result does not depend on the order).
#pragma once

#include "geometry/mesh.hpp"
#include "geometry/mesh_report.hpp"

namespace vfix::geometry {

struct CleanOptions {
  bool weld = true;
  double weld_tolerance = 0;    // m; 0: exact equality only
  bool drop_degenerate = true;  // a repeated corner, or three collinear corners (exact test)
  bool drop_duplicates = true;  // the same three vertices as an earlier triangle, either way round
  bool drop_unused = true;      // vertices no triangle uses
  // Make each connected surface consistently oriented (flipping the fewest
  // triangles); a closed one is turned to bound its volume: outward, or
  // inward when it is a cavity inside another closed surface.
  bool orient = true;
};

// Fills the cleaning fields of `report` (welded, dropped, flipped counts,
// orientable), then analyse(mesh, report). Per-triangle stiffness follows
// its triangle. Coordinates must be finite (the loaders guarantee it); with
// a non-finite one, welding is skipped and the report says so.
void clean(TriangleMesh& mesh, MeshReport& report, const CleanOptions& options = {});

}  // namespace vfix::geometry
