// Internal to the mesh readers and writers: the raw result of a parse, the
// position of a failure, and allocation-free scanning of text and binary.
//
// The readers are our own rather than CGAL's (CGAL::IO::read_polygon_soup
// and friends): a CGAL reader says only that it failed, never at which line
// or byte or what it expected there, and it allocates for a header's counts
// before it knows the file can hold them. Ours scan the bytes in place
// (string_view tokens, std::from_chars), reserve no more than the remaining
// bytes can fill, and name the place of every refusal.
#pragma once

#include <filesystem>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/mesh.hpp"

namespace vfix::geometry::mesh_io_detail {

static_assert(std::endian::native == std::endian::little,
              "the binary readers and writers assume a little-endian host");

// What a reader produces: coordinates in file units, triangles after fan
// triangulation, indices already checked against the vertex count.
struct RawMesh {
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
  // N/m, one per triangle when the faces carry a per-face 'stiffness'
  // (PLY), else empty; NaN for a face whose value is not a stiffness.
  std::vector<double> triangle_stiffness;
  std::size_t polygons = 0;  // faces with more than three corners
  std::vector<std::string> warnings;
  std::string format;  // "stl-ascii", "ply-binary-le", ...
};

struct Failure {
  std::string where;    // "line 12", "byte 84", "" for the whole file
  std::string message;
};

// Writes `bytes` to `path` through a temporary file renamed into place, so
// that a reader never sees half a file. False, with what failed in `why`.
bool write_file_replacing(const std::filesystem::path& path, std::string_view bytes,
                          std::string* why);

std::string line_at(std::size_t line);
std::string byte_at(std::size_t offset);

// A token as it may be shown in a message: at most 40 characters, with
// non-printable bytes as \xNN, in single quotes.
std::string quoted(std::string_view token);

// A number token, strictly: the whole token must be the number. A leading
// '+' is allowed (from_chars refuses it, files have it).
bool parse_double(std::string_view token, double& out);
bool parse_int(std::string_view token, long long& out);
bool is_finite(double x);

// Lines of a text, '\n' or "\r\n" terminated (a lone '\r' too), numbered
// from 1. No allocation.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  // The next line without its terminator; false at the end.
  bool next(std::string_view& line);
  std::size_t line_number() const { return line_; }  // of the last line returned
  std::size_t offset() const { return pos_; }        // byte after the last line
 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

// Whitespace-separated tokens of one line (spaces, tabs, '\v', '\f').
class Tokens {
 public:
  explicit Tokens(std::string_view line) : s_(line) {}
  bool next(std::string_view& token);
  std::string_view rest();  // what remains, leading blanks skipped
 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

// Tokens across lines, with the line of the last token; `comment` (if not
// '\0') starts a comment to the end of the line.
class TokenStream {
 public:
  explicit TokenStream(std::string_view text, char comment = '\0')
      : lines_(text), tokens_(std::string_view{}), comment_(comment) {}
  bool next(std::string_view& token);
  void skip_line() { tokens_ = Tokens(std::string_view{}); }  // the rest of the current line
  std::size_t line_number() const { return lines_.line_number(); }
  std::size_t offset() const { return lines_.offset(); }
 private:
  LineReader lines_;
  Tokens tokens_;
  char comment_;
};

// Case-insensitive ASCII comparison.
bool iequals(std::string_view a, std::string_view b);

// The first byte that is neither printable ASCII, whitespace, nor part of
// UTF-8 (>= 0x80): a control byte in what should be text. npos if none.
std::size_t first_binary_byte(std::string_view text, std::size_t limit);

// Fan triangulation of a polygon's corners into `out`: (0,i,i+1).
void add_fan(RawMesh& out, const uint32_t* corners, std::size_t n);

// How many elements of at least `min_bytes` each the rest of a file can
// hold: a reserve() never exceeds what the file could fill.
inline std::size_t capacity_for(std::size_t remaining_bytes, std::size_t min_bytes,
                                std::size_t declared) {
  const std::size_t fit = remaining_bytes / (min_bytes == 0 ? 1 : min_bytes);
  return declared < fit ? declared : fit;
}

// Little-endian loads from an unaligned buffer.
template <class T>
T load_le(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
T load_be(const char* p) {
  char b[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
  T v;
  std::memcpy(&v, b, sizeof v);
  return v;
}
template <class T>
void store_le(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  out.append(b, sizeof b);
}

// The readers, one per format file. Each fills `out` or `fail`.
bool read_stl(std::string_view bytes, RawMesh& out, Failure& fail);
bool read_obj(std::string_view bytes, RawMesh& out, Failure& fail);
// `allow_no_faces`: a vertex-only PLY (no face element, or 0 faces) reads
// as vertices without triangles instead of failing.
bool read_ply(std::string_view bytes, RawMesh& out, Failure& fail, bool allow_no_faces = false);
bool read_off(std::string_view bytes, RawMesh& out, Failure& fail);

// The writers: coordinates multiplied by `units_per_metre`.
void write_stl(const TriangleMesh& mesh, double units_per_metre, std::string& out);
void write_obj(const TriangleMesh& mesh, double units_per_metre, std::string& out);
void write_ply(const TriangleMesh& mesh, double units_per_metre, std::string& out);
void write_off(const TriangleMesh& mesh, double units_per_metre, std::string& out);

// "%.17g": shortest-enough text that reads back to the same double.
void append_number(std::string& out, double x);

}  // namespace vfix::geometry::mesh_io_detail
