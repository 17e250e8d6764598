#include "dsl/source.hpp"
#include "dsl/text.hpp"

#include <algorithm>
#include <cstdio>

namespace vfix::dsl {

uint32_t count_code_points(std::string_view s) {
  uint32_t n = 0;
  for (const char c : s)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  return n;
}

Decoded decode_utf8(std::string_view s, std::size_t i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  if (b0 < 0x80) return {b0, 1};
  uint32_t len = 0;
  int32_t cp = 0;
  int32_t min = 0;
  if ((b0 & 0xE0) == 0xC0) {
    len = 2, cp = b0 & 0x1F, min = 0x80;
  } else if ((b0 & 0xF0) == 0xE0) {
    len = 3, cp = b0 & 0x0F, min = 0x800;
  } else if ((b0 & 0xF8) == 0xF0) {
    len = 4, cp = b0 & 0x07, min = 0x10000;
  } else {
    return {-1, 1};
  }
  if (i + len > s.size()) return {-1, 1};
  for (uint32_t k = 1; k < len; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xC0) != 0x80) return {-1, 1};
    cp = (cp << 6) | (b & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return {-1, 1};
  return {cp, len};
}

namespace {

// Which of the first bytes (at most 512) are NUL, at even and at odd offsets.
struct NulParity {
  std::size_t pairs = 0, even = 0, odd = 0;
};
NulParity nul_parity(std::string_view s) {
  NulParity n;
  const std::size_t size = std::min<std::size_t>(s.size(), 512) & ~std::size_t{1};
  for (std::size_t i = 0; i < size; i += 2) {
    ++n.pairs;
    n.even += s[i] == '\0';
    n.odd += s[i + 1] == '\0';
  }
  return n;
}

}  // namespace

std::string prepare_script_text(std::string& text) {
  const std::string_view s = text;
  if (s.starts_with("\xEF\xBB\xBF")) {
    text.erase(0, 3);
    return {};
  }
  constexpr std::string_view kSave = "; save it as UTF-8";
  if (s.starts_with(std::string_view("\xFF\xFE\0\0", 4)))
    return cat("the file is UTF-32 (little-endian)", kSave);
  if (s.starts_with(std::string_view("\0\0\xFE\xFF", 4)))
    return cat("the file is UTF-32 (big-endian)", kSave);
  if (s.starts_with("\xFF\xFE")) return cat("the file is UTF-16 (little-endian)", kSave);
  if (s.starts_with("\xFE\xFF")) return cat("the file is UTF-16 (big-endian)", kSave);
  // Without a mark: most high bytes NUL and few low ones (or the reverse).
  // A UTF-8 script has no NUL at all, so a stray one or two do not count.
  const NulParity n = nul_parity(s);
  if (n.pairs > 0 && n.odd * 4 >= n.pairs * 3 && n.even * 4 < n.pairs)
    return cat("the file is UTF-16 (little-endian)", kSave);
  if (n.pairs > 0 && n.even * 4 >= n.pairs * 3 && n.odd * 4 < n.pairs)
    return cat("the file is UTF-16 (big-endian)", kSave);
  return {};
}

namespace {

// Code points a terminal would not show as themselves: C0 and C1 controls
// and DEL, and the invisible and bidirectional format characters (which
// reorder or hide what follows on the line).
bool hidden(int32_t cp) {
  return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F) || (cp >= 0x200B && cp <= 0x200F) ||
         (cp >= 0x2028 && cp <= 0x202E) || (cp >= 0x2060 && cp <= 0x2069) || cp == 0xFEFF;
}

}  // namespace

std::string printable(std::string_view s, bool keep_newlines) {
  std::string out;
  out.reserve(s.size());
  char buf[16];
  for (std::size_t i = 0; i < s.size();) {
    const Decoded d = decode_utf8(s, i);
    if (d.cp < 0) {
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(static_cast<unsigned char>(s[i])));
      out += buf;
    } else if (!hidden(d.cp) || d.cp == '\t' || (d.cp == '\n' && keep_newlines)) {
      out.append(s.substr(i, d.len));
    } else if (d.cp == 0) {
      out += "\\0";
    } else if (d.cp == '\r') {
      out += "\\r";
    } else if (d.cp == '\n') {
      out += "\\n";
    } else if (d.cp < 0x80) {
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(d.cp));
      out += buf;
    } else {
      std::snprintf(buf, sizeof buf, "\\u{%04X}", static_cast<unsigned>(d.cp));
      out += buf;
    }
    i += d.len;
  }
  return out;
}

SourceFile::SourceFile(std::string display_name, std::filesystem::path abs, std::string contents)
    : display(std::move(display_name)), absolute(std::move(abs)), text(std::move(contents)) {
  line_starts.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts.push_back(static_cast<uint32_t>(i + 1));
}

Position SourceFile::position(uint32_t offset) const {
  offset = std::min<uint32_t>(offset, static_cast<uint32_t>(text.size()));
  const auto it = std::upper_bound(line_starts.begin(), line_starts.end(), offset);
  const auto line = static_cast<uint32_t>(it - line_starts.begin());  // >= 1
  const uint32_t start = line_starts[line - 1];
  return Position{line,
                  count_code_points(std::string_view(text).substr(start, offset - start)) + 1};
}

std::string_view SourceFile::line_text(uint32_t line) const {
  if (line == 0 || line > line_starts.size()) return {};
  const uint32_t start = line_starts[line - 1];
  uint32_t end =
      line < line_starts.size() ? line_starts[line] - 1 : static_cast<uint32_t>(text.size());
  std::string_view s = std::string_view(text).substr(start, end - start);
  if (s.ends_with('\r')) s.remove_suffix(1);
  return s;
}

uint32_t SourceFile::span_length(uint32_t begin, uint32_t end) const {
  const Position p = position(begin);
  const std::string_view line = line_text(p.line);
  const uint32_t line_start = line_starts[p.line - 1];
  const uint32_t line_end = line_start + static_cast<uint32_t>(line.size());
  begin = std::min(begin, line_end);
  end = std::clamp(end, begin, line_end);
  const uint32_t n = count_code_points(std::string_view(text).substr(begin, end - begin));
  return std::max<uint32_t>(n, 1);
}

std::string_view SourceFile::slice(Span s) const {
  const auto size = static_cast<uint32_t>(text.size());
  const uint32_t b = std::min(s.begin, size);
  const uint32_t e = std::clamp(s.end, b, size);
  return std::string_view(text).substr(b, e - b);
}

uint32_t SourceSet::add(std::string display, std::filesystem::path absolute, std::string text) {
  files_.push_back(
      std::make_unique<SourceFile>(std::move(display), std::move(absolute), std::move(text)));
  return static_cast<uint32_t>(files_.size() - 1);
}

std::string SourceSet::where(Span s, uint32_t from_file) const {
  const Position p = files_[s.file]->position(s.begin);
  std::string out = s.file == from_file ? std::string() : files_[s.file]->display + ":";
  out += std::to_string(p.line);
  out += ':';
  out += std::to_string(p.column);
  return out;
}

std::string SourceSet::where_line(Span s, uint32_t from_file) const {
  const Position p = files_[s.file]->position(s.begin);
  if (s.file == from_file) return cat("line ", std::to_string(p.line));
  return cat(files_[s.file]->display, ":", std::to_string(p.line));
}

}  // namespace vfix::dsl
