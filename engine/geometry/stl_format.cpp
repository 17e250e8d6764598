// STL, ASCII and binary. Which one is decided by size first: a binary file
// is exactly 84 + 50 n bytes for the n its header declares. A leading
// "solid" proves nothing: many binary exporters begin their 80-byte header
// with it. A file is read as ASCII only when it begins with "solid", its
// size does not fit, and its first KiB is text.
#include <Eigen/Geometry>

#include <cstdint>

#include "geometry/mesh_io_detail.hpp"

namespace vfix::geometry::mesh_io_detail {
namespace {

constexpr std::size_t kHeader = 84;
constexpr std::size_t kRecord = 50;

constexpr std::string_view kBom = "\xEF\xBB\xBF";  // UTF-8 byte-order mark

bool begins_with_solid(std::string_view b) {
  if (b.substr(0, 3) == kBom) b.remove_prefix(3);
  std::size_t i = 0;
  while (i < b.size() && (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n')) ++i;
  return b.size() - i >= 5 && iequals(b.substr(i, 5), "solid");
}

bool read_binary(std::string_view b, RawMesh& out, Failure& fail) {
  const uint32_t n = load_le<uint32_t>(b.data() + 80);
  const uint64_t need = kHeader + uint64_t{kRecord} * n;
  if (n == 0) {
    fail = {byte_at(80), "the binary STL header declares 0 triangles (expected at least one)"};
    return false;
  }
  if (b.size() < need) {
    const std::size_t whole = (b.size() - kHeader) / kRecord;
    fail = {byte_at(b.size()),
            "binary STL truncated: the count at byte 80 declares " + std::to_string(n) +
                " triangles, which need " + std::to_string(need) + " bytes; the file ends after " +
                std::to_string(b.size()) + " bytes, inside triangle " + std::to_string(whole + 1)};
    return false;
  }
  if (b.size() > need) {
    out.warnings.push_back(std::to_string(b.size() - need) + " bytes after the last of the " +
                           std::to_string(n) + " triangles (byte " + std::to_string(need) +
                           " on) ignored");
  }
  out.format = "stl-binary";
  out.vertices.reserve(std::size_t{3} * n);
  out.triangles.reserve(n);
  for (uint32_t t = 0; t < n; ++t) {
    const std::size_t rec = kHeader + kRecord * std::size_t{t};
    // The stored normal (bytes 0-11) is ignored: it is often zero or stale,
    // and the orientation is taken from the winding.
    for (int v = 0; v < 3; ++v) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::size_t at = rec + 12 + 12 * static_cast<std::size_t>(v) + 4 * static_cast<std::size_t>(k);
        const auto x = static_cast<double>(load_le<float>(b.data() + at));
        if (!is_finite(x)) {
          fail = {byte_at(at), "triangle " + std::to_string(t + 1) + ", vertex " +
                                   std::to_string(v + 1) +
                                   ": non-finite coordinate (expected a finite float32)"};
          return false;
        }
        p[k] = x;
      }
      out.vertices.push_back(p);
    }
    const auto base = static_cast<uint32_t>(out.vertices.size() - 3);
    out.triangles.push_back({base, base + 1, base + 2});
  }
  return true;
}

class AsciiStl {
 public:
  AsciiStl(std::string_view b, RawMesh& out, Failure& fail) : ts_(b), out_(out), fail_(fail) {}

  bool run() {
    out_.format = "stl-ascii";
    std::string_view t;
    if (!ts_.next(t) || !iequals(t, "solid")) return expected("'solid'", t, false);
    skip_line();  // the solid's name, which may contain anything
    for (;;) {
      if (!ts_.next(t)) {
        out_.warnings.push_back("no 'endsolid' at the end of the file (it may be truncated)");
        return finish();
      }
      if (iequals(t, "endsolid")) {
        skip_line();
        if (!ts_.next(t)) return finish();
        // Some exporters write several solids into one file.
        if (!iequals(t, "solid")) return expected("'solid' or the end of the file", t, true);
        skip_line();
        continue;
      }
      if (!iequals(t, "facet")) return expected("'facet' or 'endsolid'", t, true);
      if (!facet()) return false;
    }
  }

 private:
  bool facet() {
    std::string_view t;
    if (!keyword("normal")) return false;
    // The normal's values are not checked (exporters write "nan" there); the
    // winding gives the orientation.
    for (int k = 0; k < 3; ++k)
      if (!ts_.next(t)) return expected("a normal component", t, false);
    if (!keyword("outer") || !keyword("loop")) return false;
    corners_.clear();
    for (;;) {
      if (!ts_.next(t)) return expected("'vertex' or 'endloop'", t, false);
      if (iequals(t, "endloop")) break;
      if (!iequals(t, "vertex")) return expected("'vertex' or 'endloop'", t, true);
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        if (!ts_.next(t)) return expected("a vertex coordinate", t, false);
        if (!parse_double(t, p[k])) return expected("a vertex coordinate (a number)", t, true);
        if (!is_finite(p[k])) {
          fail_ = {line_at(ts_.line_number()),
                   "non-finite coordinate " + quoted(t) + " (expected a finite number)"};
          return false;
        }
      }
      if (out_.vertices.size() >= UINT32_MAX) {
        fail_ = {line_at(ts_.line_number()), "more than 4294967295 vertices"};
        return false;
      }
      corners_.push_back(static_cast<uint32_t>(out_.vertices.size()));
      out_.vertices.push_back(p);
    }
    if (corners_.size() < 3) {
      fail_ = {line_at(ts_.line_number()), "a facet with " + std::to_string(corners_.size()) +
                                               " vertices (expected at least 3)"};
      return false;
    }
    add_fan(out_, corners_.data(), corners_.size());
    return keyword("endfacet");
  }

  bool keyword(std::string_view k) {
    std::string_view t;
    const bool got = ts_.next(t);
    if (got && iequals(t, k)) return true;
    return expected(std::string("'").append(k).append("'"), t, got);
  }

  bool expected(const std::string& what, std::string_view found, bool got) {
    fail_ = {line_at(ts_.line_number() == 0 ? 1 : ts_.line_number()),
             "expected " + what + ", found " + (got ? quoted(found) : "the end of the file")};
    return false;
  }

  bool finish() {
    if (out_.triangles.empty()) {
      fail_ = {"", "an ASCII STL with no facets (expected at least one triangle)"};
      return false;
    }
    return true;
  }

  void skip_line() { ts_.skip_line(); }

  TokenStream ts_;
  RawMesh& out_;
  Failure& fail_;
  std::vector<uint32_t> corners_;
};

}  // namespace

bool read_stl(std::string_view b, RawMesh& out, Failure& fail) {
  if (b.size() >= kHeader) {
    const uint32_t n = load_le<uint32_t>(b.data() + 80);
    if (b.size() == kHeader + uint64_t{kRecord} * n) return read_binary(b, out, fail);
  }
  if (begins_with_solid(b) && first_binary_byte(b, 1024) == std::string_view::npos)
    return AsciiStl(b.substr(0, 3) == kBom ? b.substr(3) : b, out, fail).run();
  if (b.size() < kHeader) {
    fail = {"", "not an STL file: " + std::to_string(b.size()) +
                    " bytes are too few for a binary STL (84-byte header and count) and it does "
                    "not begin with 'solid' as an ASCII STL does"};
    return false;
  }
  return read_binary(b, out, fail);
}

void write_stl(const TriangleMesh& mesh, double s, std::string& out) {
  // The header must not begin with "solid", or naive readers take it for ASCII.
  std::string header = "binary STL written by vfix";
  header.resize(80, ' ');
  out.reserve(kHeader + kRecord * mesh.triangles.size());
  out += header;
  store_le<uint32_t>(out, static_cast<uint32_t>(mesh.triangles.size()));
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] * s, b = mesh.vertices[t[1]] * s,
               c = mesh.vertices[t[2]] * s;
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    n = len > 0 ? Vec3(n / len) : Vec3::Zero();
    for (const Vec3* p : {static_cast<const Vec3*>(&n), &a, &b, &c})
      for (int k = 0; k < 3; ++k) store_le<float>(out, static_cast<float>((*p)[k]));
    store_le<uint16_t>(out, 0);
  }
}

}  // namespace vfix::geometry::mesh_io_detail
