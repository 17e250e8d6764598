#include "geometry/mesh_io.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "core/regular_file.hpp"
#include "core/units.hpp"
#include "geometry/mesh_clean.hpp"
#include "geometry/mesh_io_detail.hpp"

namespace vfix::geometry {

namespace d = mesh_io_detail;

std::string MeshLoadError::text() const {
  if (where.empty()) return file + ": " + message;
  return file + ":" + where + ": " + message;
}

namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return r;
}

bool known(std::string_view f) { return f == "stl" || f == "obj" || f == "ply" || f == "off"; }

// A format from the first bytes, for callers with no name to go by.
std::string sniff(std::string_view b) {
  d::Tokens tk(b.substr(0, b.find_first_of("\r\n")));
  std::string_view first;
  tk.next(first);
  if (first == "ply") return "ply";
  if (first.size() >= 3 && first.substr(first.size() - 3) == "OFF") return "off";
  if (d::iequals(first, "solid")) return "stl";
  if (d::first_binary_byte(b, 1024) != std::string_view::npos) return "stl";
  return "obj";
}

std::optional<LoadedMesh> refuse(MeshLoadError* error, std::string_view file, std::string where,
                                 std::string message) {
  if (error != nullptr) *error = MeshLoadError{std::string(file), std::move(where), std::move(message)};
  return std::nullopt;
}

bool parse(std::string_view fmt, std::string_view b, d::RawMesh& raw, d::Failure& f,
           bool allow_point_cloud) {
  if (fmt == "stl") return d::read_stl(b, raw, f);
  if (fmt == "obj") return d::read_obj(b, raw, f);
  if (fmt == "ply") return d::read_ply(b, raw, f, allow_point_cloud);
  return d::read_off(b, raw, f);
}

}  // namespace

std::string format_from_extension(const std::filesystem::path& path) {
  std::string ext = lower(path.extension().string());
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  return known(ext) ? ext : std::string();
}

std::optional<LoadedMesh> load_mesh_from_memory(std::string_view bytes, std::string_view name,
                                                std::string_view format_hint,
                                                const LoadOptions& options,
                                                MeshLoadError* error) {
  const double s = options.metres_per_unit;
  if (!(s > 0) || !std::isfinite(s))
    return refuse(error, name, "", "the unit must be a positive length (got " +
                                       units::format_number(s) + " m per file unit)");
  if (bytes.empty()) return refuse(error, name, "", "the file is empty (expected a mesh)");
  std::string fmt = lower(format_hint);
  if (!fmt.empty() && fmt.front() == '.') fmt.erase(0, 1);
  if (fmt.empty()) fmt = sniff(bytes);
  if (!known(fmt))
    return refuse(error, name, "", "unknown mesh format '" + fmt + "' (expected stl, obj, ply or off)");

  // A UTF-8 byte-order mark before a text format (editors on Windows add
  // one); positions stay right, lines are counted from the text.
  if ((fmt == "obj" || fmt == "off") && bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
  d::RawMesh raw;
  d::Failure f;
  if (!parse(fmt, bytes, raw, f, options.allow_point_cloud))
    return refuse(error, name, std::move(f.where), std::move(f.message));
  const bool point_cloud = raw.triangles.empty() && options.allow_point_cloud && fmt == "ply";
  if (raw.triangles.empty() && !point_cloud)
    return refuse(error, name, "", "no triangles (expected at least one)");

  LoadedMesh lm;
  lm.format = raw.format;
  // The one conversion to SI: everything downstream is in metres.
  for (std::size_t i = 0; i < raw.vertices.size(); ++i) {
    Vec3& v = raw.vertices[i];
    v *= s;
    if (!v.allFinite())
      return refuse(error, name, "", "vertex " + std::to_string(i + 1) +
                                         " overflows when converted to metres (expected a "
                                         "coordinate below 1e308 m)");
  }
  lm.mesh.vertices = std::move(raw.vertices);
  lm.mesh.triangles = std::move(raw.triangles);
  lm.mesh.triangle_stiffness = std::move(raw.triangle_stiffness);

  MeshReport& r = lm.report;
  r.file = std::string(name);
  r.format = lm.format;
  r.units = options.units_name;
  r.units_assumed = !options.units_given;
  r.vertices_in = lm.mesh.vertices.size();
  r.triangles_in = lm.mesh.triangles.size();
  r.polygons_triangulated = raw.polygons;
  r.warnings = std::move(raw.warnings);
  if (point_cloud) {
    // Nothing to clean or analyse without faces: welding would reorder the
    // points a caller writes back in their order.
    r.vertices = lm.mesh.vertices.size();
    if (!lm.mesh.vertices.empty()) {
      r.bbox_min = r.bbox_max = lm.mesh.vertices.front();
      for (const Vec3& v : lm.mesh.vertices) {
        r.bbox_min = r.bbox_min.cwiseMin(v);
        r.bbox_max = r.bbox_max.cwiseMax(v);
      }
    }
    return lm;
  }
  CleanOptions co;
  co.weld_tolerance = options.weld_tolerance;
  if (options.clean) clean(lm.mesh, r, co);
  else analyse(lm.mesh, r);
  if (lm.mesh.triangles.empty())
    return refuse(error, name, "", "all " + std::to_string(r.triangles_in) +
                                       " triangles are degenerate or repeated (expected a "
                                       "surface with area)");
  if (r.units_assumed) {
    const double extent = (r.bbox_max - r.bbox_min).maxCoeff();
    if (extent > 10.0)
      r.warnings.push_back("the mesh is " + units::format_number(extent) +
                           " m across in metres: if the file is in millimetres, give its unit "
                           "(units mm)");
  }
  return lm;
}

std::optional<LoadedMesh> load_mesh(const std::filesystem::path& path, const LoadOptions& options,
                                    MeshLoadError* error) {
  const std::string name = path.string();
  const std::string fmt = format_from_extension(path);
  if (fmt.empty())
    return refuse(error, name, "", "unknown extension '" + path.extension().string() +
                                       "' (expected .stl, .obj, .ply or .off)");
  // A FIFO or a device is refused before it is opened (opening a FIFO
  // blocks): core/regular_file.hpp.
  FileError fe;
  const std::optional<std::string> bytes = read_regular_file(path, &fe);
  if (!bytes)
    return refuse(error, name, "", fe.message + (fe.code == 0 ? " (expected a mesh file)" : ""));
  return load_mesh_from_memory(*bytes, name, fmt, options, error);
}

std::optional<std::string> encode_mesh(const TriangleMesh& mesh, std::string_view format,
                                       double metres_per_unit, std::string* error) {
  const auto fail = [&](std::string m) -> std::optional<std::string> {
    if (error != nullptr) *error = std::move(m);
    return std::nullopt;
  };
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit))
    return fail("the unit must be a positive length");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (uint32_t i : mesh.triangles[t])
      if (i >= mesh.vertices.size())
        return fail("triangle " + std::to_string(t) + " refers to vertex " + std::to_string(i) +
                    ", the mesh has " + std::to_string(mesh.vertices.size()));
  const std::string f = lower(format);
  const double k = 1.0 / metres_per_unit;
  std::string out;
  if (f == "stl") {
    if (mesh.triangles.size() > UINT32_MAX) return fail("too many triangles for binary STL");
    d::write_stl(mesh, k, out);
  } else if (f == "ply") {
    d::write_ply(mesh, k, out);
  } else if (f == "obj") {
    d::write_obj(mesh, k, out);
  } else if (f == "off") {
    d::write_off(mesh, k, out);
  } else {
    return fail("unknown mesh format '" + f + "' (expected stl, obj, ply or off)");
  }
  return out;
}

namespace mesh_io_detail {

bool write_file_replacing(const std::filesystem::path& path, std::string_view bytes,
                          std::string* why) {
  const auto fail = [&](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  // Only a regular file is replaced: renaming over a FIFO or a device
  // (/dev/null, as root) would put a file in its place.
  if (const std::optional<FileError> bad = check_output_file(path)) return fail(bad->message);
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  {
    FileError fe;
    FileDescriptor out = open_output_file(tmp, &fe);
    if (!out) return fail(fe.message);
    if (!write_all(out.get(), bytes.data(), bytes.size(), &fe)) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return fail(fe.message);
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why_rename = ec.message();
    std::filesystem::remove(tmp, ec);
    return fail("cannot rename into place: " + why_rename);
  }
  return true;
}

}  // namespace mesh_io_detail

bool write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                double metres_per_unit, std::string* error) {
  const std::string name = path.string();
  const auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = name + ": " + m;
    return false;
  };
  const std::string fmt = format_from_extension(path);
  if (fmt.empty())
    return fail("unknown extension '" + path.extension().string() +
                "' (expected .stl, .obj, .ply or .off)");
  std::string why;
  const auto bytes = encode_mesh(mesh, fmt, metres_per_unit, &why);
  if (!bytes) return fail(why);
  if (!mesh_io_detail::write_file_replacing(path, *bytes, &why)) return fail(why);
  return true;
}

}  // namespace vfix::geometry
