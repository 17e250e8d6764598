// Wavefront OBJ: 'v' and 'f' only. Texture and normal references in a face
// ("1/2/3", "1//3") are dropped, negative indices count back from the last
// vertex defined, polygons are fan-triangulated. Materials, groups and the
// other statements do not change the surface, so they are skipped (and a
// missing .mtl is never looked for).
#include <algorithm>
#include <array>

#include "geometry/mesh_io_detail.hpp"

namespace vfix::geometry::mesh_io_detail {
namespace {

// Statements of the OBJ specification that carry nothing a triangle surface
// needs.
constexpr std::array<std::string_view, 37> kIgnored{
    "vt",    "vn",     "vp",       "o",        "g",         "s",        "usemtl", "mtllib",
    "l",     "p",      "cstype",   "deg",      "bmat",      "step",     "curv",   "curv2",
    "surf",  "parm",   "trim",     "hole",     "scrv",      "sp",       "end",    "con",
    "mg",    "bevel",  "c_interp", "d_interp", "lod",       "usemap",   "maplib", "shadow_obj",
    "trace_obj", "ctech", "stech", "call", "csh"};

bool is_identifier(std::string_view t) {
  return std::all_of(t.begin(), t.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_';
  });
}

std::size_t line_of_offset(std::string_view b, std::size_t offset) {
  return 1 + static_cast<std::size_t>(std::count(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

}  // namespace

bool read_obj(std::string_view b, RawMesh& out, Failure& fail) {
  out.format = "obj";
  if (const std::size_t bad = first_binary_byte(b, b.size()); bad != std::string_view::npos) {
    fail = {line_at(line_of_offset(b, bad)),
            "byte " + std::to_string(bad) + " is a control byte " + quoted(b.substr(bad, 1)) +
                " (expected OBJ text): this is not an OBJ file"};
    return false;
  }
  LineReader lines(b);
  std::string_view line;
  std::vector<uint32_t> corners;
  // Positive indices may refer to vertices defined later in the file, so
  // they are checked at the end, against the largest one and its line.
  long long max_index = 0;
  std::size_t max_index_line = 0;
  std::size_t unknown = 0, unknown_line = 0;
  std::string unknown_first;
  while (lines.next(line)) {
    if (auto c = line.find('#'); c != std::string_view::npos) line = line.substr(0, c);
    Tokens tk(line);
    std::string_view key;
    if (!tk.next(key)) continue;
    const std::size_t ln = lines.line_number();
    if (key == "v") {
      Vec3 p;
      std::string_view t;
      for (int k = 0; k < 3; ++k) {
        if (!tk.next(t)) {
          fail = {line_at(ln), "a vertex with " + std::to_string(k) +
                                   " coordinates (expected 'v x y z')"};
          return false;
        }
        if (!parse_double(t, p[k])) {
          fail = {line_at(ln), "expected a vertex coordinate (a number), found " + quoted(t)};
          return false;
        }
        if (!is_finite(p[k])) {
          fail = {line_at(ln), "non-finite coordinate " + quoted(t) + " (expected a finite number)"};
          return false;
        }
      }
      // A fourth value (w) or three more (a vertex colour) are ignored.
      if (out.vertices.size() >= UINT32_MAX) {
        fail = {line_at(ln), "more than 4294967295 vertices"};
        return false;
      }
      out.vertices.push_back(p);
    } else if (key == "f" || key == "fo") {
      corners.clear();
      std::string_view t;
      while (tk.next(t)) {
        const std::string_view v = t.substr(0, t.find('/'));
        long long i = 0;
        if (!parse_int(v, i) || i == 0) {
          fail = {line_at(ln), "expected a vertex index (a non-zero integer, optionally "
                               "followed by /texture/normal), found " + quoted(t)};
          return false;
        }
        const auto defined = static_cast<long long>(out.vertices.size());
        if (i < 0) {
          if (-i > defined) {
            fail = {line_at(ln), "relative vertex index " + std::to_string(i) + " reaches before "
                                 "the first vertex (" + std::to_string(defined) +
                                 " vertices defined so far)"};
            return false;
          }
          i = defined + i + 1;
        }
        if (i > UINT32_MAX) {
          fail = {line_at(ln), "vertex index " + std::to_string(i) + " is beyond any mesh"};
          return false;
        }
        if (i > max_index) {
          max_index = i;
          max_index_line = ln;
        }
        corners.push_back(static_cast<uint32_t>(i - 1));
      }
      if (corners.size() < 3) {
        fail = {line_at(ln), "a face with " + std::to_string(corners.size()) +
                                 " vertices (expected at least 3)"};
        return false;
      }
      add_fan(out, corners.data(), corners.size());
    } else if (std::find(kIgnored.begin(), kIgnored.end(), key) != kIgnored.end()) {
      continue;
    } else if (is_identifier(key)) {
      if (unknown++ == 0) {
        unknown_first = std::string(key);
        unknown_line = ln;
      }
    } else {
      fail = {line_at(ln), "expected an OBJ statement ('v', 'f', 'vt', 'vn', 'g', ...), found " +
                               quoted(key)};
      return false;
    }
  }
  if (unknown > 0) {
    out.warnings.push_back(std::to_string(unknown) + " unknown statement(s) ignored, the first '" +
                           unknown_first + "' at line " + std::to_string(unknown_line));
  }
  if (max_index > static_cast<long long>(out.vertices.size())) {
    fail = {line_at(max_index_line),
            "vertex index " + std::to_string(max_index) + " out of range: the file defines " +
                std::to_string(out.vertices.size()) + " vertices (expected 1.." +
                std::to_string(out.vertices.size()) + ")"};
    return false;
  }
  if (out.triangles.empty()) {
    fail = {"", out.vertices.empty()
                    ? std::string("no vertices and no faces (expected 'v' and 'f' statements)")
                    : std::to_string(out.vertices.size()) +
                          " vertices but no faces (expected 'f' statements: a point cloud is "
                          "not a surface)"};
    return false;
  }
  return true;
}

void write_obj(const TriangleMesh& mesh, double s, std::string& out) {
  out += "# written by vfix\n";
  for (const Vec3& v : mesh.vertices) {
    out += "v";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_number(out, v[k] * s);
    }
    out += '\n';
  }
  for (const Triangle& t : mesh.triangles) {
    out += "f";
    for (uint32_t i : t) {
      out += ' ';
      out += std::to_string(uint64_t{i} + 1);
    }
    out += '\n';
  }
}

}  // namespace vfix::geometry::mesh_io_detail
