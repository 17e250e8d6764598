// Diagnostic::render and CompileResult::render: the one text format of the
// DSL's messages (docs/dsl.md, "Messages"). The caret line repeats the
// source line's tabs so that the caret sits under the span in any terminal.
#include "dsl/compile.hpp"
#include "dsl/text.hpp"

#include <string_view>

namespace vfix::dsl {
namespace {

std::string_view severity_name(Severity s) {
  switch (s) {
    case Severity::kError: return "error";
    case Severity::kWarning: return "warning";
    case Severity::kNote: return "note";
  }
  return "error";
}

// The first `columns - 1` code points of `line` as padding: tabs kept, the
// rest spaces (one per code point, however many bytes it takes).
std::string caret_padding(std::string_view line, uint32_t column) {
  std::string pad;
  uint32_t seen = 0;
  for (std::size_t i = 0; i < line.size() && seen + 1 < column; ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if ((c & 0xC0) == 0x80) continue;
    pad += c == '\t' ? '\t' : ' ';
    ++seen;
  }
  while (seen + 1 < column) {
    pad += ' ';
    ++seen;
  }
  return pad;
}

void append_count(std::string& out, uint32_t n, std::string_view what) {
  out += std::to_string(n);
  out += ' ';
  out += what;
  if (n != 1) out += 's';
}

}  // namespace

std::string Diagnostic::render() const {
  std::string out = file;
  if (line > 0) {
    out += cat(":", std::to_string(line));
    if (column > 0) out += cat(":", std::to_string(column));
  }
  if (!out.empty()) out += ": ";
  out += severity_name(severity);
  out += ": ";
  out += summary;
  out += '\n';
  if (line > 0) {
    const std::string number = std::to_string(line);
    const std::string gutter(4 + number.size(), ' ');
    out += cat("    ", number, " | ", source_line, "\n");
    out += cat(gutter, " | ", caret_padding(source_line, column), "^");
    out += std::string(length > 1 ? length - 1 : 0, '~');
    out += '\n';
  }
  if (!detail.empty()) out += cat("  ", detail, "\n");
  return out;
}

std::string CompileResult::render() const {
  std::string out;
  uint32_t warnings = 0;
  for (const Diagnostic& d : diagnostics) {
    out += d.render();
    if (d.severity == Severity::kWarning) ++warnings;
  }
  if (error_count > 0 || warnings > 0) {
    std::string summary;
    if (error_count > 0) append_count(summary, error_count, "error");
    if (warnings > 0) {
      if (!summary.empty()) summary += ", ";
      append_count(summary, warnings, "warning");
    }
    out += cat(summary, "\n");
  }
  return out;
}

}  // namespace vfix::dsl
