// OFF (Object File Format), line by line after '#' comments and blank lines
// are removed. Quirks accepted: the header keyword with its variants (COFF,
// NOFF, STOFF, ...), counts on the header's own line ("OFF 8 6 12"), no
// header at all (the file starts with its counts), a missing edge count,
// and extra values (normals, colours) after a vertex or a face.
#include "geometry/mesh_io_detail.hpp"

namespace vfix::geometry::mesh_io_detail {
namespace {

class ContentLines {
 public:
  explicit ContentLines(std::string_view b) : lines_(b) {}
  // The next line with something left after its comment is cut off.
  bool next(std::string_view& line) {
    while (lines_.next(line)) {
      if (auto c = line.find('#'); c != std::string_view::npos) line = line.substr(0, c);
      Tokens probe(line);
      std::string_view t;
      if (probe.next(t)) return true;
    }
    return false;
  }
  std::size_t line_number() const { return lines_.line_number() == 0 ? 1 : lines_.line_number(); }
  std::size_t remaining(std::size_t total) const { return total - lines_.offset(); }

 private:
  LineReader lines_;
};

// "OFF" with an optional prefix of the letters S T C N 4 n (ST: texture
// coordinates, C: colours, N: normals, 4/n: higher dimensions).
bool is_header(std::string_view t, std::string& dims_error) {
  if (t.size() < 3 || t.substr(t.size() - 3) != "OFF") return false;
  for (char c : t.substr(0, t.size() - 3)) {
    if (c == '4' || c == 'n') {
      dims_error = quoted(t) + " is a 4- or n-dimensional OFF (expected 3D vertices)";
      return true;
    }
    if (c != 'S' && c != 'T' && c != 'C' && c != 'N') return false;
  }
  return true;
}

}  // namespace

bool read_off(std::string_view b, RawMesh& out, Failure& fail) {
  out.format = "off";
  ContentLines lines(b);
  std::string_view line, t;
  if (!lines.next(line)) {
    fail = {"", "no content (expected 'OFF' and the vertex and face counts)"};
    return false;
  }
  Tokens tk(line);
  tk.next(t);
  std::string dims_error;
  if (is_header(t, dims_error)) {
    if (!dims_error.empty()) {
      fail = {line_at(lines.line_number()), dims_error};
      return false;
    }
    if (Tokens probe(tk.rest()); probe.next(t) && t == "BINARY") {
      fail = {line_at(lines.line_number()), "binary OFF is not supported (expected ASCII OFF)"};
      return false;
    }
    if (tk.rest().empty()) {  // the counts are on a line of their own
      if (!lines.next(line)) {
        fail = {line_at(lines.line_number()),
                "expected the vertex and face counts, found the end of the file"};
        return false;
      }
      tk = Tokens(line);
    }
  } else {
    long long probe = 0;
    if (!parse_int(t, probe)) {
      fail = {line_at(lines.line_number()), "expected 'OFF' or the vertex count, found " + quoted(t)};
      return false;
    }
    tk = Tokens(line);  // no header: this line holds the counts
  }

  long long nv = -1, nf = -1;
  t = {};
  for (long long* n : {&nv, &nf}) {
    if (!tk.next(t) || !parse_int(t, *n) || *n < 0) {
      fail = {line_at(lines.line_number()),
              std::string("expected the ") + (n == &nv ? "vertex" : "face") +
                  " count (a non-negative integer), found " +
                  (t.empty() ? std::string("nothing") : quoted(t))};
      return false;
    }
    t = {};
  }
  // The edge count, if present, is not used: many writers put 0 there.
  const std::size_t counts_line = lines.line_number();
  if (nv > static_cast<long long>(UINT32_MAX) - 1) {
    fail = {line_at(counts_line), "vertex count " + std::to_string(nv) +
                                      " exceeds the 4294967294 a mesh can index"};
    return false;
  }
  if (nf == 0) {
    fail = {line_at(counts_line), "the face count is 0 (expected at least one face)"};
    return false;
  }
  out.vertices.reserve(capacity_for(lines.remaining(b.size()), 6, static_cast<std::size_t>(nv)));
  for (long long i = 0; i < nv; ++i) {
    if (!lines.next(line)) {
      fail = {line_at(lines.line_number()), "expected vertex " + std::to_string(i + 1) + " of " +
                                                std::to_string(nv) + ", found the end of the file"};
      return false;
    }
    Tokens vt(line);
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      if (!vt.next(t)) {
        fail = {line_at(lines.line_number()),
                "vertex " + std::to_string(i + 1) + " of " + std::to_string(nv) + " has " +
                    std::to_string(k) + " coordinates (expected 3)"};
        return false;
      }
      if (!parse_double(t, p[k])) {
        fail = {line_at(lines.line_number()), "expected a coordinate of vertex " +
                                                  std::to_string(i + 1) + " (a number), found " +
                                                  quoted(t)};
        return false;
      }
      if (!is_finite(p[k])) {
        fail = {line_at(lines.line_number()),
                "non-finite coordinate " + quoted(t) + " (expected a finite number)"};
        return false;
      }
    }
    out.vertices.push_back(p);
  }
  out.triangles.reserve(capacity_for(lines.remaining(b.size()), 8, static_cast<std::size_t>(nf)));
  std::vector<uint32_t> corners;
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(line)) {
      fail = {line_at(lines.line_number()), "expected face " + std::to_string(f + 1) + " of " +
                                                std::to_string(nf) + ", found the end of the file"};
      return false;
    }
    Tokens ft(line);
    long long n = 0;
    ft.next(t);
    if (!parse_int(t, n) || n < 3) {
      fail = {line_at(lines.line_number()),
              "expected the corner count of face " + std::to_string(f + 1) +
                  " (an integer, at least 3), found " + quoted(t)};
      return false;
    }
    corners.clear();
    for (long long k = 0; k < n; ++k) {
      long long i = 0;
      if (!ft.next(t)) {
        fail = {line_at(lines.line_number()), "face " + std::to_string(f + 1) + " declares " +
                                                  std::to_string(n) + " corners but lists " +
                                                  std::to_string(k)};
        return false;
      }
      if (!parse_int(t, i)) {
        fail = {line_at(lines.line_number()),
                "expected a vertex index (an integer), found " + quoted(t)};
        return false;
      }
      if (i < 0 || i >= nv) {
        fail = {line_at(lines.line_number()),
                "vertex index " + std::to_string(i) + " out of range (expected 0.." +
                    std::to_string(nv - 1) + ": the file has " + std::to_string(nv) + " vertices)"};
        return false;
      }
      corners.push_back(static_cast<uint32_t>(i));
    }
    // Anything after the corners is a colour: ignored.
    add_fan(out, corners.data(), corners.size());
  }
  if (lines.next(line)) {
    out.warnings.push_back("content after the last face, from line " +
                           std::to_string(lines.line_number()) + ", ignored");
  }
  return true;
}

void write_off(const TriangleMesh& mesh, double s, std::string& out) {
  out += "OFF\n# written by vfix\n";
  out += std::to_string(mesh.vertices.size()) + " " + std::to_string(mesh.triangles.size()) +
         " 0\n";
  for (const Vec3& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) {
      if (k > 0) out += ' ';
      append_number(out, v[k] * s);
    }
    out += '\n';
  }
  for (const Triangle& t : mesh.triangles) {
    out += "3";
    for (uint32_t i : t) {
      out += ' ';
      out += std::to_string(i);
    }
    out += '\n';
  }
}

}  // namespace vfix::geometry::mesh_io_detail
