// Point sets from files, for registration: x y z text (whitespace- or
// comma-separated), PLY point clouds (a vertex element, no faces), and the
// vertices of any mesh load_mesh reads (STL, OBJ, OFF, PLY with faces).
// A point set is written back in its own format and order, so that a
// transformed copy lines up with the original line for line, vertex for
// vertex (an xyz file keeps its header, comments and separators; a mesh its
// triangles).
//
// Converts to metres once, at the read; writes convert back. A malformed
// file is refused as load_mesh refuses one: the file, the line (text) or
// byte offset (binary), and what was expected there.
//
// Threads: [main/modeler]; every function here allocates; nothing throws.
#pragma once

#include <cstddef>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/mesh.hpp"
#include "geometry/mesh_io.hpp"

namespace vfix::geometry {

enum class PointFileKind { xyz, ply_cloud, mesh };

// Where an xyz file's three numbers of a point are, as byte ranges into its
// text: a write replaces exactly those and copies everything else.
struct XyzSpan {
  std::array<uint32_t, 3> begin{}, end{};
};

struct PointFile {
  PointFileKind kind = PointFileKind::xyz;
  std::string format;          // "xyz", "ply-ascii", "ply-binary-le", "stl-binary", ...
  std::string extension;       // lower case, without the dot: "xyz", "csv", "ply", "stl"
  std::vector<Vec3> points;    // m, in the file's order (a mesh's vertices as read)
  TriangleMesh mesh;           // kind mesh: as read (not cleaned), vertices == points
  std::string text;            // kind xyz: the file's bytes, for writing it back
  std::vector<XyzSpan> spans;  // kind xyz: one per point
  bool has_header = false;     // kind xyz: a first line of column names
  std::vector<std::string> warnings;
};

struct PointLoadOptions {
  double metres_per_unit = 1.0;  // length of one file unit in metres
  std::size_t min_points = 1;    // fewer is refused, naming the count
};

// Extensions read as x y z text.
bool is_xyz_extension(std::string_view ext);  // "xyz", "txt", "csv", "pts", no dot

// By extension: .xyz/.txt/.csv/.pts text, .ply (a cloud or a mesh), .stl,
// .obj, .off meshes (case-insensitive).
std::optional<PointFile> load_points(const std::filesystem::path& path,
                                     const PointLoadOptions& options, MeshLoadError* error);

// The same from bytes; `extension` as above ("xyz", "ply", ...). `name` is
// used in messages only.
std::optional<PointFile> load_points_from_memory(std::string_view bytes, std::string_view name,
                                                 std::string_view extension,
                                                 const PointLoadOptions& options,
                                                 MeshLoadError* error);

// x y z text only: one point per line, numbers separated by blanks or by
// commas; '#' starts a comment; blank lines are skipped; a first line of
// names ("x,y,z") is a header. Exactly three numbers a line, finite.
std::optional<PointFile> parse_xyz(std::string_view text, std::string_view name,
                                   const PointLoadOptions& options, MeshLoadError* error);

// The bytes of `like` with its points replaced by `points` (metres, as many
// as like.points, in its order): the same text layout, a PLY cloud as PLY
// (binary little endian, doubles), a mesh in its extension's format with the
// same triangles. nullopt and a sentence in `error` otherwise.
std::optional<std::string> encode_points(const PointFile& like, const std::vector<Vec3>& points,
                                         double metres_per_unit, std::string* error);

// encode_points, written through a temporary file renamed into place. The
// format follows `like`, whatever the path's extension. False and a
// sentence naming the file in `error`.
bool write_points(const std::filesystem::path& path, const PointFile& like,
                  const std::vector<Vec3>& points, double metres_per_unit, std::string* error);

}  // namespace vfix::geometry
