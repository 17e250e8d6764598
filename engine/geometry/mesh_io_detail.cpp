#include "geometry/mesh_io_detail.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace vfix::geometry::mesh_io_detail {

std::string line_at(std::size_t line) { return "line " + std::to_string(line); }
std::string byte_at(std::size_t offset) { return "byte " + std::to_string(offset); }

std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string r = "'";
  const std::size_t n = token.size() < kMax ? token.size() : kMax;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      r += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      r += buf;
    }
  }
  if (token.size() > kMax) r += "...";
  r += "'";
  return r;
}

bool parse_double(std::string_view t, double& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  // Out-of-range magnitudes come back as result_out_of_range: refuse them
  // as the non-finite numbers they would become.
  return ec == std::errc() && p == t.data() + t.size();
}

bool parse_int(std::string_view t, long long& out) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  return ec == std::errc() && p == t.data() + t.size();
}

bool is_finite(double x) { return std::isfinite(x); }

bool LineReader::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  std::size_t end = pos_;
  while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
  line = text_.substr(pos_, end - pos_);
  if (end < text_.size()) {
    if (text_[end] == '\r' && end + 1 < text_.size() && text_[end + 1] == '\n') ++end;
    ++end;
  }
  pos_ = end;
  ++line_;
  return true;
}

namespace {
bool blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
}  // namespace

bool Tokens::next(std::string_view& token) {
  while (pos_ < s_.size() && blank(s_[pos_])) ++pos_;
  if (pos_ >= s_.size()) return false;
  const std::size_t start = pos_;
  while (pos_ < s_.size() && !blank(s_[pos_])) ++pos_;
  token = s_.substr(start, pos_ - start);
  return true;
}

std::string_view Tokens::rest() {
  while (pos_ < s_.size() && blank(s_[pos_])) ++pos_;
  return s_.substr(pos_);
}

bool TokenStream::next(std::string_view& token) {
  for (;;) {
    if (tokens_.next(token)) {
      if (comment_ == '\0' || token.front() != comment_) return true;
      tokens_ = Tokens(std::string_view{});  // the rest of the line is a comment
      continue;
    }
    std::string_view line;
    if (!lines_.next(line)) return false;
    if (comment_ != '\0') {
      if (auto c = line.find(comment_); c != std::string_view::npos) line = line.substr(0, c);
    }
    tokens_ = Tokens(line);
  }
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

std::size_t first_binary_byte(std::string_view text, std::size_t limit) {
  const std::size_t n = text.size() < limit ? text.size() : limit;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\v' && c != '\f')
      return i;
    if (c == 0x7f) return i;
  }
  return std::string_view::npos;
}

void add_fan(RawMesh& out, const uint32_t* corners, std::size_t n) {
  for (std::size_t i = 1; i + 1 < n; ++i)
    out.triangles.push_back({corners[0], corners[i], corners[i + 1]});
  if (n > 3) ++out.polygons;
}

void append_number(std::string& out, double x) {
  char buf[32];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, x);
  if (ec == std::errc()) out.append(buf, p);
  else out += "0";  // cannot happen for a finite double in 32 bytes
}

}  // namespace vfix::geometry::mesh_io_detail
