// Loading and writing triangle meshes: STL (ASCII and binary), OBJ, PLY
// (ASCII, binary little and big endian) and OFF. A load converts to metres
// once, cleans (mesh_clean.hpp) and reports (mesh_report.hpp); a malformed
// file is refused with the file, the line (text) or byte offset (binary),
// and what was expected there.
//
// Threads: [main/modeler]; every function here allocates. Nothing throws:
// failures come back as a MeshLoadError or an error string.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "geometry/mesh.hpp"
#include "geometry/mesh_report.hpp"

namespace vfix::geometry {

struct LoadOptions {
  // Length of one file unit in metres (0.001 for a file in millimetres). The
  // formats carry no units, so the caller must know; see `units_given`.
  double metres_per_unit = 1.0;
  std::string units_name = "m";  // for the report only
  bool units_given = false;      // false: the report says the unit was assumed
  bool clean = true;             // weld, drop degenerate/duplicate faces, orient
  double weld_tolerance = 0;     // m; 0 welds exactly equal vertices only (mesh_clean.hpp)
  // PLY only: a file with a vertex element and no (or 0) faces loads as a
  // mesh without triangles, uncleaned, instead of being refused; for callers
  // that want points (registration), not a surface.
  bool allow_point_cloud = false;
};

struct MeshLoadError {
  std::string file;     // as the caller named it
  std::string where;    // "line 12", "byte 84", or "" when it is the whole file
  std::string message;  // what was wrong and what was expected
  // "file:line 12: expected ...", or "file: message" without a position.
  std::string text() const;
};

struct LoadedMesh {
  TriangleMesh mesh;    // metres
  MeshReport report;
  std::string format;   // "stl-ascii", "stl-binary", "obj", "ply-ascii",
                        // "ply-binary-le", "ply-binary-be", "off"
};

// The format by file extension, case-insensitive: "stl", "obj", "ply",
// "off", or "" when the extension is none of them.
std::string format_from_extension(const std::filesystem::path& path);

std::optional<LoadedMesh> load_mesh(const std::filesystem::path& path,
                                    const LoadOptions& options, MeshLoadError* error);

// The same from bytes in memory. `name` is used in messages only;
// `format_hint` is "stl", "obj", "ply", "off", an extension (".STL"), or ""
// to recognise the format from the content.
std::optional<LoadedMesh> load_mesh_from_memory(std::string_view bytes, std::string_view name,
                                                std::string_view format_hint,
                                                const LoadOptions& options,
                                                MeshLoadError* error);

// The bytes of a mesh in a format ("stl" binary, "ply" binary little endian,
// "obj", "off"), coordinates divided by `metres_per_unit`. nullopt and a
// sentence in `error` for an unknown format or a non-positive unit.
std::optional<std::string> encode_mesh(const TriangleMesh& mesh, std::string_view format,
                                       double metres_per_unit, std::string* error);

// Writes by extension (.stl binary, .ply binary, .obj, .off, case-insensitive)
// through a temporary file renamed into place, so that a reader never sees a
// half-written mesh. False and a sentence naming the file in `error`.
bool write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                double metres_per_unit, std::string* error);

}  // namespace vfix::geometry
