#include "dsl/source.hpp"
#include "dsl/text.hpp"

#include <algorithm>

namespace vfix::dsl {

uint32_t count_code_points(std::string_view s) {
  uint32_t n = 0;
  for (const char c : s)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  return n;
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
