#include "geometry/point_io.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "core/regular_file.hpp"
#include "geometry/mesh_io_detail.hpp"

namespace vfix::geometry {

// A named namespace, not only an anonymous one: unity builds merge this file
// with mesh_io.cpp, whose anonymous helpers have the same names.
namespace point_io_impl {
namespace {

namespace md = mesh_io_detail;

std::string lower_ascii(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return r;
}

std::optional<PointFile> refuse(MeshLoadError* error, std::string_view file, std::string where,
                                std::string message) {
  if (error != nullptr) *error = MeshLoadError{std::string(file), std::move(where), std::move(message)};
  return std::nullopt;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

// One field of a line: its byte range within the file.
struct Field {
  std::size_t begin = 0, end = 0;
};

// Splits `line` (at `base` in the file) on commas if it has any, else on
// blanks; fields are trimmed. At most `max` are kept, the count is exact.
std::size_t split(std::string_view line, std::size_t base, Field* fields, std::size_t max) {
  std::size_t n = 0;
  const auto add = [&](std::size_t b, std::size_t e) {
    while (b < e && is_blank(line[b])) ++b;
    while (e > b && is_blank(line[e - 1])) --e;
    if (n < max) fields[n] = {base + b, base + e};
    ++n;
  };
  if (line.find(',') != std::string_view::npos) {
    std::size_t start = 0;
    for (std::size_t i = 0; i <= line.size(); ++i) {
      if (i == line.size() || line[i] == ',') {
        add(start, i);
        start = i + 1;
      }
    }
    return n;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i == line.size()) break;
    const std::size_t b = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    add(b, i);
  }
  return n;
}

std::string point_count_refusal(std::size_t n, std::size_t min) {
  return std::to_string(n) + (n == 1 ? " point" : " points") + " (expected at least " +
         std::to_string(min) + ")";
}

void append_shortest(std::string& out, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

}  // namespace
}  // namespace point_io_impl

bool is_xyz_extension(std::string_view ext) {
  const std::string e = point_io_impl::lower_ascii(ext);
  return e == "xyz" || e == "txt" || e == "csv" || e == "pts";
}

std::optional<PointFile> parse_xyz(std::string_view text, std::string_view name,
                                   const PointLoadOptions& options, MeshLoadError* error) {
  using point_io_impl::refuse;
  using point_io_impl::Field;
  using point_io_impl::split;
  namespace md = mesh_io_detail;
  const double s = options.metres_per_unit;
  if (!(s > 0) || !std::isfinite(s))
    return refuse(error, name, "", "the unit must be a positive length");
  if (text.empty()) return refuse(error, name, "", "the file is empty (expected lines of x y z)");
  if (text.size() > UINT32_MAX) return refuse(error, name, "", "larger than 4 GiB");
  if (const std::size_t bad = md::first_binary_byte(text, text.size()); bad != std::string_view::npos) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[bad]));
    return refuse(error, name, md::byte_at(bad),
                  std::string("control byte ") + hex + " in a text file (expected lines of x y z)");
  }
  PointFile pf;
  pf.kind = PointFileKind::xyz;
  pf.format = "xyz";
  // An editor's UTF-8 byte-order mark is kept in the text (a write copies
  // it) but is not part of the first line's first field.
  const std::size_t bom = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  md::LineReader lines(text.substr(bom));
  std::string_view line;
  bool seen_content = false;
  constexpr std::size_t kMax = 4;
  Field f[kMax];
  while (lines.next(line)) {
    const std::size_t ln = lines.line_number();
    // data() is inside `text`: the line's offset in the file.
    const auto base = static_cast<std::size_t>(line.data() - text.data());
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const std::size_t n = split(line, base, f, kMax);
    if (n == 0 || (n == 1 && f[0].begin == f[0].end)) continue;  // blank or comment only
    const bool first = !seen_content;
    seen_content = true;
    double v[3] = {0, 0, 0};
    std::size_t numeric = 0;
    const std::size_t shown = n < kMax ? n : kMax;
    for (std::size_t k = 0; k < shown; ++k) {
      double x = 0;
      if (md::parse_double(text.substr(f[k].begin, f[k].end - f[k].begin), x)) ++numeric;
    }
    if (first && numeric == 0) {
      // Column names ("x y z", "X,Y,Z"): a header, once, before the data.
      pf.has_header = true;
      continue;
    }
    if (n != 3)
      return refuse(error, name, md::line_at(ln),
                    "expected 3 coordinates (x y z), found " + std::to_string(n) +
                        (n == 1 ? " field" : " fields"));
    static constexpr const char* kAxis[3] = {"x", "y", "z"};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string_view tok = text.substr(f[k].begin, f[k].end - f[k].begin);
      if (tok.empty())
        return refuse(error, name, md::line_at(ln),
                      std::string("empty field for ") + kAxis[k] + " (expected a number)");
      if (!md::parse_double(tok, v[k]))
        return refuse(error, name, md::line_at(ln),
                      std::string("expected a number for ") + kAxis[k] + ", found " + md::quoted(tok));
      if (!md::is_finite(v[k]))
        return refuse(error, name, md::line_at(ln),
                      "non-finite coordinate " + md::quoted(tok) + " (expected a finite number)");
    }
    // The one conversion to SI.
    const Vec3 p = Vec3(v[0], v[1], v[2]) * s;
    if (!p.allFinite())
      return refuse(error, name, md::line_at(ln),
                    "coordinate overflows when converted to metres (expected below 1e308 m)");
    pf.points.push_back(p);
    XyzSpan sp;
    for (std::size_t k = 0; k < 3; ++k) {
      sp.begin[k] = static_cast<uint32_t>(f[k].begin);
      sp.end[k] = static_cast<uint32_t>(f[k].end);
    }
    pf.spans.push_back(sp);
  }
  if (pf.points.empty())
    return refuse(error, name, "",
                  std::string(pf.has_header ? "a header and no points" : "no points") +
                      " (expected lines of x y z)");
  if (pf.points.size() < options.min_points)
    return refuse(error, name, "", point_io_impl::point_count_refusal(pf.points.size(), options.min_points));
  pf.text = std::string(text);
  return pf;
}

std::optional<PointFile> load_points_from_memory(std::string_view bytes, std::string_view name,
                                                 std::string_view extension,
                                                 const PointLoadOptions& options,
                                                 MeshLoadError* error) {
  using point_io_impl::refuse;
  using point_io_impl::lower_ascii;
  std::string ext = lower_ascii(extension);
  if (!ext.empty() && ext.front() == '.') ext.erase(0, 1);
  if (is_xyz_extension(ext)) {
    auto pf = parse_xyz(bytes, name, options, error);
    if (pf) pf->extension = ext;
    return pf;
  }
  if (ext != "ply" && ext != "stl" && ext != "obj" && ext != "off")
    return refuse(error, name, "",
                  "unknown extension '" + std::string(extension) +
                      "' (expected .xyz, .txt, .csv, .pts, .ply, .stl, .obj or .off)");
  LoadOptions lo;
  lo.metres_per_unit = options.metres_per_unit;
  lo.units_given = true;
  // Cleaning welds and drops vertices: the points must stay those of the
  // file, in its order, for the write back.
  lo.clean = false;
  lo.allow_point_cloud = true;
  auto m = load_mesh_from_memory(bytes, name, ext, lo, error);
  if (!m) return std::nullopt;
  PointFile pf;
  pf.extension = ext;
  pf.format = m->format;
  pf.kind = m->mesh.triangles.empty() ? PointFileKind::ply_cloud : PointFileKind::mesh;
  pf.points = m->mesh.vertices;
  // The parser's warnings only: an uncleaned mesh always looks open and
  // unwelded (an STL's vertices are repeated per triangle), which says
  // nothing about its points.
  for (std::string& w : m->report.warnings) {
    static constexpr std::string_view kTopology[] = {"open:", "non-manifold:", "inconsistent orientation:",
                                                     "not orientable:", "closed but inward-facing"};
    bool topology = false;
    for (std::string_view t : kTopology) topology = topology || w.rfind(t, 0) == 0;
    if (!topology) pf.warnings.push_back(std::move(w));
  }
  if (pf.kind == PointFileKind::mesh) pf.mesh = std::move(m->mesh);
  if (pf.points.size() < options.min_points)
    return refuse(error, name, "", point_io_impl::point_count_refusal(pf.points.size(), options.min_points));
  return pf;
}

std::optional<PointFile> load_points(const std::filesystem::path& path,
                                     const PointLoadOptions& options, MeshLoadError* error) {
  using point_io_impl::refuse;
  using point_io_impl::lower_ascii;
  const std::string name = path.string();
  std::string ext = path.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  const std::string e = lower_ascii(ext);
  if (!is_xyz_extension(e) && e != "ply" && e != "stl" && e != "obj" && e != "off")
    return refuse(error, name, "",
                  "unknown extension '" + path.extension().string() +
                      "' (expected .xyz, .txt, .csv, .pts, .ply, .stl, .obj or .off)");
  // Refused before it is opened unless regular: core/regular_file.hpp.
  FileError fe;
  const std::optional<std::string> bytes = read_regular_file(path, &fe);
  if (!bytes)
    return refuse(error, name, "",
                  fe.message + (fe.code == 0 ? " (expected a point or mesh file)" : ""));
  return load_points_from_memory(*bytes, name, e, options, error);
}

std::optional<std::string> encode_points(const PointFile& like, const std::vector<Vec3>& points,
                                         double metres_per_unit, std::string* error) {
  const auto fail = [&](std::string m) -> std::optional<std::string> {
    if (error != nullptr) *error = std::move(m);
    return std::nullopt;
  };
  if (points.size() != like.points.size())
    return fail(std::to_string(points.size()) + " points to write in place of " +
                std::to_string(like.points.size()));
  if (!(metres_per_unit > 0) || !std::isfinite(metres_per_unit))
    return fail("the unit must be a positive length");
  const double k = 1.0 / metres_per_unit;
  switch (like.kind) {
    case PointFileKind::xyz: {
      if (like.spans.size() != points.size()) return fail("the text layout does not match the points");
      std::string out;
      out.reserve(like.text.size() + points.size() * 24);
      std::size_t pos = 0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        for (std::size_t a = 0; a < 3; ++a) {
          const XyzSpan& sp = like.spans[i];
          if (sp.begin[a] < pos || sp.end[a] > like.text.size())
            return fail("the text layout does not match the text");
          out.append(like.text, pos, sp.begin[a] - pos);
          point_io_impl::append_shortest(out, points[i][static_cast<Eigen::Index>(a)] * k);
          pos = sp.end[a];
        }
      }
      out.append(like.text, pos, std::string::npos);
      return out;
    }
    case PointFileKind::ply_cloud: {
      TriangleMesh cloud;
      cloud.vertices = points;
      return encode_mesh(cloud, "ply", metres_per_unit, error);
    }
    case PointFileKind::mesh: {
      TriangleMesh m = like.mesh;
      m.vertices = points;
      return encode_mesh(m, like.extension, metres_per_unit, error);
    }
  }
  return fail("unknown point file kind");
}

bool write_points(const std::filesystem::path& path, const PointFile& like,
                  const std::vector<Vec3>& points, double metres_per_unit, std::string* error) {
  const std::string name = path.string();
  const auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = name + ": " + m;
    return false;
  };
  std::string why;
  const auto bytes = encode_points(like, points, metres_per_unit, &why);
  if (!bytes) return fail(why);
  if (!mesh_io_detail::write_file_replacing(path, *bytes, &why)) return fail(why);
  return true;
}

}  // namespace vfix::geometry
