#include "geometry/curve_csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <system_error>

#include "core/regular_file.hpp"

namespace vfix::geometry {
namespace {

constexpr const char* kAxis[3] = {"x", "y", "z"};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// ';' wins over ',' so that a semicolon file with decimal commas is reported
// field by field instead of as a column count that makes no sense.
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  char sep = 0;
  if (line.find(';') != std::string_view::npos) {
    sep = ';';
  } else if (line.find(',') != std::string_view::npos) {
    sep = ',';
  }
  if (sep != 0) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t end = line.find(sep, start);
      fields.push_back(trim(line.substr(start, end == std::string_view::npos ? end : end - start)));
      if (end == std::string_view::npos) break;
      start = end + 1;
    }
    return fields;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

enum class Parsed { ok, not_a_number, not_finite };

Parsed parse_number(std::string_view field, double& value) {
  std::string_view digits = field;
  // from_chars refuses a leading '+', which spreadsheets write.
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  if (digits.empty()) return Parsed::not_a_number;
  const char* end = digits.data() + digits.size();
  const auto r = std::from_chars(digits.data(), end, value);
  if (r.ec == std::errc::result_out_of_range) return Parsed::not_finite;
  if (r.ec != std::errc() || r.ptr != end) return Parsed::not_a_number;
  return std::isfinite(value) ? Parsed::ok : Parsed::not_finite;
}

[[noreturn]] void fail(std::string_view name, std::size_t line, const std::string& what) {
  std::ostringstream m;
  m << name << ':' << line << ": " << what;
  throw CurveCsvError(m.str());
}

// Built by append: GCC 12's -Wrestrict misfires on chained operator+ of
// short strings (GCC bug 105651).
std::string quoted(std::string_view s) {
  std::string q;
  q.reserve(s.size() + 2);
  q.push_back('\'');
  q.append(s);
  q.push_back('\'');
  return q;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

CurvePoints parse_curve_csv(std::string_view text, std::string_view name,
                            const CurveCsvOptions& options) {
  if (!(options.metres_per_unit > 0) || !std::isfinite(options.metres_per_unit)) {
    throw std::invalid_argument("parse_curve_csv: metres_per_unit must be positive and finite");
  }
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM

  CurvePoints out;
  bool seen_content = false;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    std::string_view line = text.substr(pos, eol == std::string_view::npos ? eol : eol - pos);
    pos = eol == std::string_view::npos ? text.size() : eol + 1;
    ++line_no;

    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> fields = split_fields(line);

    double v[3] = {0, 0, 0};
    if (!seen_content) {
      seen_content = true;
      // A header is a first line in which nothing reads as a number; a line
      // that is partly numeric is a broken data line and reported as such.
      bool any_number = false;
      for (std::string_view f : fields) {
        double ignored = 0;
        if (parse_number(f, ignored) != Parsed::not_a_number) any_number = true;
      }
      if (!any_number) continue;
    }
    if (fields.size() != 3) {
      fail(name, line_no, "expected 3 columns (x, y, z), found " + std::to_string(fields.size()));
    }
    for (int c = 0; c < 3; ++c) {
      const std::string col = "column " + std::to_string(c + 1) + " (" + kAxis[c] + ")";
      if (fields[c].empty()) fail(name, line_no, col + ": expected a number, found an empty field");
      switch (parse_number(fields[c], v[c])) {
        case Parsed::ok:
          break;
        case Parsed::not_a_number: {
          std::string what = col + ": expected a number, found " + quoted(fields[c]);
          if (fields[c].find(',') != std::string_view::npos) what += " (decimal commas are not read)";
          fail(name, line_no, what);
        }
        case Parsed::not_finite:
          fail(name, line_no, col + ": expected a finite number, found " + quoted(fields[c]));
      }
    }
    const Vec3 p = Vec3(v[0], v[1], v[2]) * options.metres_per_unit;
    if (!p.allFinite()) {
      fail(name, line_no, "the point overflows when converted to metres");
    }
    if (!out.points.empty() && (p - out.points.back()).norm() <= options.duplicate_tolerance) {
      out.dropped_lines.push_back(line_no);
      continue;
    }
    out.points.push_back(p);
    out.lines.push_back(line_no);
  }

  if (out.points.size() < options.min_points) {
    std::ostringstream m;
    m << name << ": expected at least " << plural(options.min_points, "point", "points")
      << ", found " << out.points.size();
    if (!out.dropped_lines.empty()) {
      m << " (after dropping " << plural(out.dropped_lines.size(), "consecutive duplicate", "consecutive duplicates")
        << " at line" << (out.dropped_lines.size() == 1 ? " " : "s ");
      for (std::size_t i = 0; i < out.dropped_lines.size() && i < 5; ++i) {
        m << (i ? ", " : "") << out.dropped_lines[i];
      }
      if (out.dropped_lines.size() > 5) m << ", ...";
      m << ')';
    }
    throw CurveCsvError(m.str());
  }
  return out;
}

CurvePoints read_curve_csv(const std::string& path, const CurveCsvOptions& options) {
  // Refused before it is opened unless regular: core/regular_file.hpp.
  FileError fe;
  const std::optional<std::string> text = read_regular_file(path, &fe);
  if (!text)
    throw CurveCsvError(path + ": " + fe.message + (fe.code == 0 ? " (expected a CSV file)" : ""));
  return parse_curve_csv(*text, path, options);
}

std::string format_curve_csv(const std::vector<Vec3>& points, double metres_per_unit) {
  std::string out = metres_per_unit == kMillimetres ? "x_mm,y_mm,z_mm\n"
                    : metres_per_unit == kMetres    ? "x_m,y_m,z_m\n"
                                                    : "x,y,z\n";
  char buf[128];
  for (const Vec3& p : points) {
    const Vec3 q = p / metres_per_unit;
    char* it = buf;
    char* const end = buf + sizeof buf;
    for (int c = 0; c < 3; ++c) {
      if (c) *it++ = ',';
      it = std::to_chars(it, end, q[c]).ptr;  // shortest round-trip form
    }
    *it++ = '\n';
    out.append(buf, static_cast<std::size_t>(it - buf));
  }
  return out;
}

}  // namespace vfix::geometry
