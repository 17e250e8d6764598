// PLY, ASCII and binary (both byte orders). Only the vertex element's x, y,
// z, the face element's vertex_indices (or vertex_index) list and its
// optional scalar `stiffness` (any numeric type, N/m, the tissue stiffness
// the palpation fixture renders) are used; other properties (normals,
// colours, in any order and type) and other elements are skipped by their
// declared types. Polygons are fan-triangulated; every triangle of a face
// gets the face's stiffness. NaN means "no annotation"; a stiffness that is
// negative or infinite is kept as NaN too, with one warning for the file. Stiffness is
// per face and is not scaled by the file's length unit: it is always N/m.
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "geometry/mesh_io_detail.hpp"

namespace vfix::geometry::mesh_io_detail {
namespace {

enum class Type : uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Type> type_named(std::string_view n) {
  struct Name {
    std::string_view name;
    Type type;
  };
  static constexpr std::array<Name, 16> kNames{{
      {"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
      {"short", Type::i16},  {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
      {"int", Type::i32},    {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
      {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64},
  }};
  for (const Name& x : kNames)
    if (x.name == n) return x.type;
  return std::nullopt;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8: case Type::u8: return 1;
    case Type::i16: case Type::u16: return 2;
    case Type::i32: case Type::u32: case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 1;
}

bool is_integer(Type t) { return t != Type::f32 && t != Type::f64; }

struct Property {
  std::string_view name;
  Type type = Type::f32;
  bool list = false;
  Type count_type = Type::u8;
  std::size_t line = 0;
};

struct Element {
  std::string_view name;
  uint64_t count = 0;
  std::vector<Property> props;
  std::size_t line = 0;
  // For the vertex element: which properties are x, y, z.
  std::array<int, 3> xyz{-1, -1, -1};
  // For the face element: which property is the index list, and which
  // the (scalar) stiffness, if any.
  int indices = -1;
  int stiffness = -1;
};

enum class Encoding : uint8_t { ascii, le, be };

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  std::size_t body = 0;        // byte offset of the body
  std::size_t body_line = 0;   // line number of the body's first line (ASCII)
  int vertex = -1, face = -1;  // element indices
};

bool read_header(std::string_view b, Header& h, Failure& fail) {
  LineReader lines(b);
  std::string_view line, t;
  const bool got = lines.next(line);
  Tokens first(line);
  if (!got || !first.next(t) || t != "ply" || first.next(t)) {
    fail = {line_at(1), "expected 'ply' as the first line, found " + quoted(line)};
    return false;
  }
  bool have_format = false;
  while (lines.next(line)) {
    const std::size_t ln = lines.line_number();
    Tokens tk(line);
    if (!tk.next(t)) continue;
    if (t == "comment" || t == "obj_info") continue;
    if (t == "end_header") {
      if (!have_format) {
        fail = {line_at(ln), "no 'format' line before 'end_header'"};
        return false;
      }
      h.body = lines.offset();
      h.body_line = ln + 1;
      return true;
    }
    if (t == "format") {
      std::string_view enc, ver;
      tk.next(enc);
      tk.next(ver);
      if (enc == "ascii") h.encoding = Encoding::ascii;
      else if (enc == "binary_little_endian") h.encoding = Encoding::le;
      else if (enc == "binary_big_endian") h.encoding = Encoding::be;
      else {
        fail = {line_at(ln), "expected 'ascii', 'binary_little_endian' or 'binary_big_endian' "
                             "after 'format', found " + quoted(enc)};
        return false;
      }
      if (ver != "1.0") {
        fail = {line_at(ln), "expected format version '1.0', found " + quoted(ver)};
        return false;
      }
      have_format = true;
    } else if (t == "element") {
      Element e;
      e.line = ln;
      std::string_view count;
      long long n = -1;
      if (!tk.next(e.name) || !tk.next(count) || !parse_int(count, n) || n < 0) {
        fail = {line_at(ln), "expected 'element NAME COUNT' with a non-negative count"};
        return false;
      }
      e.count = static_cast<uint64_t>(n);
      h.elements.push_back(e);
    } else if (t == "property") {
      if (h.elements.empty()) {
        fail = {line_at(ln), "a property before any element (expected 'element NAME COUNT' first)"};
        return false;
      }
      Property p;
      p.line = ln;
      std::string_view ty;
      tk.next(ty);
      if (ty == "list") {
        std::string_view ct, it;
        tk.next(ct);
        tk.next(it);
        const auto c = type_named(ct);
        const auto i = type_named(it);
        if (!c || !is_integer(*c) || !i) {
          fail = {line_at(ln), "expected 'property list COUNT_TYPE ITEM_TYPE NAME' with an integer "
                               "count type (uchar, int, ...), found " + quoted(line)};
          return false;
        }
        p.list = true;
        p.count_type = *c;
        p.type = *i;
      } else {
        const auto s = type_named(ty);
        if (!s) {
          fail = {line_at(ln), "unknown property type " + quoted(ty) +
                                   " (expected char, uchar, short, ushort, int, uint, float, "
                                   "double or their sized names)"};
          return false;
        }
        p.type = *s;
      }
      if (!tk.next(p.name)) {
        fail = {line_at(ln), "a property without a name"};
        return false;
      }
      h.elements.back().props.push_back(p);
    } else {
      fail = {line_at(ln), "expected 'format', 'element', 'property', 'comment' or 'end_header', "
                           "found " + quoted(t)};
      return false;
    }
  }
  fail = {line_at(lines.line_number()), "the header has no 'end_header' line"};
  return false;
}

bool find_roles(Header& h, Failure& fail, bool allow_no_faces) {
  for (std::size_t e = 0; e < h.elements.size(); ++e) {
    Element& el = h.elements[e];
    if (el.name == "vertex" && h.vertex < 0) {
      h.vertex = static_cast<int>(e);
      for (std::size_t p = 0; p < el.props.size(); ++p) {
        const Property& pr = el.props[p];
        for (int k = 0; k < 3; ++k) {
          if (pr.name == std::string_view(&"xyz"[k], 1) && el.xyz[static_cast<std::size_t>(k)] < 0) {
            if (pr.list) {
              fail = {line_at(pr.line), "vertex property " + quoted(pr.name) + " is a list (expected a number)"};
              return false;
            }
            el.xyz[static_cast<std::size_t>(k)] = static_cast<int>(p);
          }
        }
      }
      for (int k = 0; k < 3; ++k) {
        if (el.xyz[static_cast<std::size_t>(k)] < 0) {
          fail = {line_at(el.line), std::string("the vertex element has no property '") +
                                        "xyz"[k] + "' (expected x, y and z)"};
          return false;
        }
      }
      if (el.count > UINT32_MAX - 1u) {
        fail = {line_at(el.line), "vertex count " + std::to_string(el.count) +
                                      " exceeds the 4294967294 a mesh can index"};
        return false;
      }
    } else if (el.name == "face" && h.face < 0) {
      h.face = static_cast<int>(e);
      for (std::size_t p = 0; p < el.props.size(); ++p) {
        const Property& pr = el.props[p];
        if (pr.list && (pr.name == "vertex_indices" || pr.name == "vertex_index")) {
          if (!is_integer(pr.type)) {
            fail = {line_at(pr.line), "the face indices are declared as floating point "
                                      "(expected an integer type: int, uint, ...)"};
            return false;
          }
          el.indices = static_cast<int>(p);
          break;
        }
      }
      for (std::size_t p = 0; p < el.props.size(); ++p) {
        if (!el.props[p].list && el.props[p].name == "stiffness") {
          el.stiffness = static_cast<int>(p);
          break;
        }
      }
      if (el.indices < 0) {
        fail = {line_at(el.line), "the face element has no 'vertex_indices' list property"};
        return false;
      }
    }
  }
  if (h.vertex < 0) {
    fail = {"", "the header declares no 'vertex' element"};
    return false;
  }
  if (!allow_no_faces && (h.face < 0 || h.elements[static_cast<std::size_t>(h.face)].count == 0)) {
    fail = {"", h.face < 0 ? "the header declares no 'face' element (a point cloud is not a surface)"
                           : "the header declares 0 faces (expected at least one)"};
    return false;
  }
  return true;
}

// What both encodings share: collecting vertices and faces, checking indices.
class Collector {
 public:
  Collector(const Header& h, RawMesh& out) : h_(h), out_(out) {}

  void vertex_value(int k, double x) { cur_[k] = x; }
  void end_vertex() { out_.vertices.push_back(cur_); }
  void begin_face() {
    corners_.clear();
    stiffness_ = std::numeric_limits<double>::quiet_NaN();
  }
  void face_stiffness(double k) {
    if (std::isnan(k)) return;  // written for "no annotation": kept, silently
    if (k >= 0 && is_finite(k)) {
      stiffness_ = k;
    } else {
      ++bad_stiffness_;
      if (first_bad_ == 0) first_bad_ = out_.triangle_stiffness.size() + 1;
    }
  }
  bool corner(long long i, const std::string& where, Failure& fail) {
    if (i < 0 || i >= static_cast<long long>(nv())) {
      fail = {where, "vertex index " + std::to_string(i) + " out of range (expected 0.." +
                         std::to_string(static_cast<long long>(nv()) - 1) + ": the file has " +
                         std::to_string(nv()) + " vertices)"};
      return false;
    }
    corners_.push_back(static_cast<uint32_t>(i));
    return true;
  }
  bool end_face(uint64_t face, const std::string& where, Failure& fail) {
    if (corners_.size() < 3) {
      fail = {where, "face " + std::to_string(face + 1) + " has " +
                         std::to_string(corners_.size()) + " vertices (expected at least 3)"};
      return false;
    }
    add_fan(out_, corners_.data(), corners_.size());
    if (annotated()) out_.triangle_stiffness.resize(out_.triangles.size(), stiffness_);
    return true;
  }
  bool annotated() const { return h_.elements[static_cast<std::size_t>(h_.face)].stiffness >= 0; }
  // After the body: the one warning for values that are no stiffness.
  void finish() {
    if (bad_stiffness_ > 0)
      out_.warnings.push_back(std::to_string(bad_stiffness_) +
                              " face stiffness value(s) negative or infinite (first at "
                              "triangle " + std::to_string(first_bad_) +
                              "): kept as no annotation");
  }
  uint64_t nv() const { return h_.elements[static_cast<std::size_t>(h_.vertex)].count; }

 private:
  const Header& h_;
  RawMesh& out_;
  Vec3 cur_ = Vec3::Zero();
  std::vector<uint32_t> corners_;
  double stiffness_ = 0;
  std::size_t bad_stiffness_ = 0, first_bad_ = 0;
};

// Which role a property plays: 0..2 a coordinate, 3 the face indices, 4 the
// face stiffness, -1 none.
constexpr int kRoleIndices = 3, kRoleStiffness = 4;
int role_of(const Header& h, std::size_t e, std::size_t p) {
  const Element& el = h.elements[e];
  if (static_cast<int>(e) == h.vertex) {
    for (int k = 0; k < 3; ++k)
      if (el.xyz[static_cast<std::size_t>(k)] == static_cast<int>(p)) return k;
  }
  if (static_cast<int>(e) == h.face && el.indices == static_cast<int>(p)) return kRoleIndices;
  if (static_cast<int>(e) == h.face && el.stiffness == static_cast<int>(p)) return kRoleStiffness;
  return -1;
}

bool read_ascii_body(std::string_view b, const Header& h, RawMesh& out, Failure& fail) {
  TokenStream ts(b.substr(h.body));
  Collector c(h, out);
  std::string_view t;
  const auto here = [&] { return line_at(h.body_line + (ts.line_number() == 0 ? 0 : ts.line_number() - 1)); };
  const std::size_t remaining = b.size() - h.body;
  for (std::size_t e = 0; e < h.elements.size(); ++e) {
    const Element& el = h.elements[e];
    const bool is_vertex = static_cast<int>(e) == h.vertex, is_face = static_cast<int>(e) == h.face;
    // An element without properties occupies no text, however many it counts.
    if (el.props.empty()) continue;
    if (is_vertex) out.vertices.reserve(capacity_for(remaining, 6, el.count));
    if (is_face) out.triangles.reserve(capacity_for(remaining, 8, el.count));
    if (is_face && c.annotated()) out.triangle_stiffness.reserve(capacity_for(remaining, 8, el.count));
    for (uint64_t i = 0; i < el.count; ++i) {
      if (is_face) c.begin_face();
      for (std::size_t p = 0; p < el.props.size(); ++p) {
        const Property& pr = el.props[p];
        const int role = role_of(h, e, p);
        const auto missing = [&] {
          fail = {here(), "expected property '" + std::string(pr.name) + "' of " +
                              std::string(el.name) + " " + std::to_string(i + 1) + " of " +
                              std::to_string(el.count) + ", found the end of the file"};
          return false;
        };
        if (!ts.next(t)) return missing();
        if (!pr.list) {
          double x = 0;
          if (!parse_double(t, x)) {
            fail = {here(), "expected a number for property '" + std::string(pr.name) +
                                "', found " + quoted(t)};
            return false;
          }
          if (role >= 0 && role < 3) {
            if (!is_finite(x)) {
              fail = {here(), "non-finite coordinate " + quoted(t) + " (expected a finite number)"};
              return false;
            }
            c.vertex_value(role, x);
          } else if (role == kRoleStiffness) {
            c.face_stiffness(x);
          }
          continue;
        }
        long long n = 0;
        if (!parse_int(t, n) || n < 0) {
          fail = {here(), "expected the length of list '" + std::string(pr.name) +
                              "' (a non-negative integer), found " + quoted(t)};
          return false;
        }
        for (long long k = 0; k < n; ++k) {
          if (!ts.next(t)) return missing();
          long long v = 0;
          double x = 0;
          if (role == kRoleIndices ? !parse_int(t, v) : !parse_double(t, x)) {
            fail = {here(), std::string(role == kRoleIndices ? "expected a vertex index (an integer)"
                                                  : "expected a number") +
                                " in list '" + std::string(pr.name) + "', found " + quoted(t)};
            return false;
          }
          if (role == kRoleIndices && !c.corner(v, here(), fail)) return false;
        }
      }
      if (is_vertex) c.end_vertex();
      if (is_face && !c.end_face(i, here(), fail)) return false;
    }
  }
  c.finish();
  if (ts.next(t)) out.warnings.push_back("content after the last element, from " + here() + ", ignored");
  return true;
}

class BinaryBody {
 public:
  BinaryBody(std::string_view b, const Header& h, RawMesh& out, Failure& fail)
      : b_(b), h_(h), out_(out), fail_(fail), c_(h, out), pos_(h.body),
        be_(h.encoding == Encoding::be) {}

  bool run() {
    for (std::size_t e = 0; e < h_.elements.size(); ++e) {
      const Element& el = h_.elements[e];
      if (!element(e, el)) return false;
    }
    c_.finish();
    if (pos_ < b_.size()) {
      out_.warnings.push_back(std::to_string(b_.size() - pos_) +
                              " bytes after the last element (byte " + std::to_string(pos_) +
                              " on) ignored");
    }
    return true;
  }

 private:
  bool element(std::size_t e, const Element& el) {
    if (el.props.empty()) return true;  // no bytes, however many it counts
    const bool is_vertex = static_cast<int>(e) == h_.vertex, is_face = static_cast<int>(e) == h_.face;
    // Elements without lists have a fixed record size: check the whole
    // element fits before reserving or reading any of it.
    std::size_t fixed = 0, min_record = 0;
    bool has_list = false;
    for (const Property& p : el.props) {
      if (p.list) {
        has_list = true;
        min_record += size_of(p.count_type);
      } else {
        fixed += size_of(p.type);
        min_record += size_of(p.type);
      }
    }
    const std::size_t remaining = b_.size() - pos_;
    if (!has_list && fixed > 0 && el.count > remaining / fixed) {
      fail_ = {byte_at(pos_), "PLY body truncated: element '" + std::string(el.name) + "' needs " +
                                  std::to_string(el.count) + " x " + std::to_string(fixed) +
                                  " bytes from here, the file has " + std::to_string(remaining) +
                                  " left"};
      return false;
    }
    if (has_list && min_record > 0 && el.count > remaining / min_record) {
      fail_ = {byte_at(pos_), "PLY body truncated: element '" + std::string(el.name) + "' declares " +
                                  std::to_string(el.count) + " records of at least " +
                                  std::to_string(min_record) + " bytes, the file has " +
                                  std::to_string(remaining) + " left"};
      return false;
    }
    if (is_vertex) out_.vertices.reserve(el.count);
    if (is_face) out_.triangles.reserve(capacity_for(remaining, min_record + 3, el.count));
    if (is_face && c_.annotated())
      out_.triangle_stiffness.reserve(capacity_for(remaining, min_record + 3, el.count));
    for (uint64_t i = 0; i < el.count; ++i) {
      if (is_face) c_.begin_face();
      for (std::size_t p = 0; p < el.props.size(); ++p) {
        const Property& pr = el.props[p];
        const int role = role_of(h_, e, p);
        if (!pr.list) {
          if (!need(size_of(pr.type), el, i)) return false;
          if (role >= 0 && role < 3) {
            const double x = real(pr.type);
            if (!is_finite(x)) {
              fail_ = {byte_at(pos_), std::string(el.name) + " " + std::to_string(i + 1) +
                                          ": non-finite coordinate " + quoted(pr.name) +
                                          " (expected a finite number)"};
              return false;
            }
            c_.vertex_value(role, x);
          } else if (role == kRoleStiffness) {
            c_.face_stiffness(real(pr.type));
          }
          pos_ += size_of(pr.type);
          continue;
        }
        if (!need(size_of(pr.count_type), el, i)) return false;
        const long long n = integer(pr.count_type);
        if (n < 0) {
          fail_ = {byte_at(pos_), "negative list length " + std::to_string(n) + " in " +
                                      std::string(el.name) + " " + std::to_string(i + 1)};
          return false;
        }
        pos_ += size_of(pr.count_type);
        const std::size_t item = size_of(pr.type);
        if (static_cast<uint64_t>(n) > (b_.size() - pos_) / item) {
          fail_ = {byte_at(pos_), "PLY body truncated: list '" + std::string(pr.name) + "' of " +
                                      std::string(el.name) + " " + std::to_string(i + 1) + " of " +
                                      std::to_string(el.count) + " declares " + std::to_string(n) +
                                      " items of " + std::to_string(item) + " bytes, the file has " +
                                      std::to_string(b_.size() - pos_) + " left"};
          return false;
        }
        if (role == kRoleIndices) {
          for (long long k = 0; k < n; ++k) {
            if (!c_.corner(integer(pr.type), byte_at(pos_), fail_)) return false;
            pos_ += item;
          }
        } else {
          pos_ += item * static_cast<std::size_t>(n);
        }
      }
      if (is_vertex) c_.end_vertex();
      if (is_face && !c_.end_face(i, byte_at(pos_), fail_)) return false;
    }
    return true;
  }

  bool need(std::size_t n, const Element& el, uint64_t i) {
    if (b_.size() - pos_ >= n) return true;
    fail_ = {byte_at(pos_), "PLY body truncated in " + std::string(el.name) + " " +
                                std::to_string(i + 1) + " of " + std::to_string(el.count) +
                                " (expected " + std::to_string(n) + " more bytes, the file has " +
                                std::to_string(b_.size() - pos_) + ")"};
    return false;
  }

  template <class T>
  T load() const {
    return be_ ? load_be<T>(b_.data() + pos_) : load_le<T>(b_.data() + pos_);
  }

  long long integer(Type t) const {
    switch (t) {
      case Type::i8: return load<int8_t>();
      case Type::u8: return load<uint8_t>();
      case Type::i16: return load<int16_t>();
      case Type::u16: return load<uint16_t>();
      case Type::i32: return load<int32_t>();
      case Type::u32: return load<uint32_t>();
      case Type::f32: case Type::f64: break;  // refused by the header
    }
    return -1;
  }

  double real(Type t) const {
    switch (t) {
      case Type::f32: return static_cast<double>(load<float>());
      case Type::f64: return load<double>();
      default: return static_cast<double>(integer(t));
    }
  }

  std::string_view b_;
  const Header& h_;
  RawMesh& out_;
  Failure& fail_;
  Collector c_;
  std::size_t pos_;
  bool be_;
};

}  // namespace

bool read_ply(std::string_view b, RawMesh& out, Failure& fail, bool allow_no_faces) {
  Header h;
  if (!read_header(b, h, fail) || !find_roles(h, fail, allow_no_faces)) return false;
  switch (h.encoding) {
    case Encoding::ascii: out.format = "ply-ascii"; return read_ascii_body(b, h, out, fail);
    case Encoding::le: out.format = "ply-binary-le"; break;
    case Encoding::be: out.format = "ply-binary-be"; break;
  }
  return BinaryBody(b, h, out, fail).run();
}

void write_ply(const TriangleMesh& mesh, double s, std::string& out) {
  // Doubles, so that a write and a read give back the same coordinates.
  out += "ply\nformat binary_little_endian 1.0\ncomment written by vfix\n";
  out += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  out += "property list uchar uint vertex_indices\n";
  // The per-triangle stiffness (N/m, never scaled), when there is one per
  // triangle; NaN ("none") is written as is and read back as NaN.
  const bool annotated = !mesh.triangles.empty() && mesh.triangle_stiffness.size() == mesh.triangles.size();
  if (annotated) out += "property double stiffness\n";
  out += "end_header\n";
  out.reserve(out.size() + 24 * mesh.vertices.size() + (annotated ? 21 : 13) * mesh.triangles.size());
  for (const Vec3& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) store_le<double>(out, v[k] * s);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    store_le<uint8_t>(out, 3);
    for (uint32_t i : mesh.triangles[f]) store_le<uint32_t>(out, i);
    if (annotated) store_le<double>(out, mesh.triangle_stiffness[f]);
  }
}

}  // namespace vfix::geometry::mesh_io_detail
