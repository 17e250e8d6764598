// Diagnostic::render and CompileResult::render: the one text format of the
// DSL's messages (docs/dsl.md, "Messages"). The caret line repeats the
// source line's tabs so that the caret sits under the span in any terminal.
#include "dsl/compile.hpp"
#include "dsl/loader.hpp"
#include "dsl/source.hpp"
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

// The source line as echoed (printable(): a CR shows as \r, a NUL as \0)
// and the caret line under it. Columns count code points as
// count_code_points does, a lead byte and the continuation bytes after it
// being one; padding is a space per column of the echo, tabs kept, so the
// caret and its tildes sit under the span's echo however wide its escapes.
struct Echo {
  std::string line;
  std::string caret;
};
Echo echo(std::string_view line, uint32_t column, uint32_t length) {
  Echo e;
  const uint32_t first = column > 0 ? column - 1 : 0;  // 0-based unit of the caret
  const uint32_t last = first + (length > 0 ? length : 1);
  uint32_t unit = 0;
  uint32_t marked = 0;
  for (std::size_t i = 0; i < line.size();) {
    std::size_t j = i + 1;
    while (j < line.size() && (static_cast<unsigned char>(line[j]) & 0xC0) == 0x80) ++j;
    const std::string_view raw = line.substr(i, j - i);
    const std::string shown = printable(raw);
    e.line += shown;
    const uint32_t width = shown == raw ? 1 : count_code_points(shown);
    // Continuation bytes that open the line follow no lead: no column.
    const bool counts = (static_cast<unsigned char>(line[i]) & 0xC0) != 0x80;
    if (!counts || unit < first) {
      e.caret += raw == "\t" ? std::string("\t") : std::string(width, ' ');
    } else if (unit < last) {
      e.caret += marked == 0 ? cat("^", std::string(width - 1, '~')) : std::string(width, '~');
      marked += width;
    }
    unit += counts ? 1 : 0;
    i = j;
  }
  // A span past the line's end (a missing ')' at the end of the line).
  for (; unit < first; ++unit) e.caret += ' ';
  for (; unit < last; ++unit) e.caret += marked++ == 0 ? '^' : '~';
  return e;
}

void append_count(std::string& out, uint32_t n, std::string_view what) {
  out += std::to_string(n);
  out += ' ';
  out += what;
  if (n != 1) out += 's';
}

}  // namespace

std::string Diagnostic::render() const {
  std::string out = printable(file);
  if (line > 0) {
    out += cat(":", std::to_string(line));
    if (column > 0) out += cat(":", std::to_string(column));
  }
  if (!out.empty()) out += ": ";
  out += severity_name(severity);
  out += ": ";
  out += printable(summary, true);
  out += '\n';
  if (line > 0) {
    const std::string number = std::to_string(line);
    const std::string gutter(4 + number.size(), ' ');
    const Echo e = echo(source_line, column, length);
    out += cat("    ", number, " | ", e.line, "\n");
    out += cat(gutter, " | ", e.caret, "\n");
  }
  if (!detail.empty()) out += cat("  ", printable(detail, true), "\n");
  return out;
}

Diagnostic diagnostic_at(const SpecOrigin& origin, Severity severity, std::string summary,
                         std::string detail) {
  Diagnostic d;
  d.severity = severity;
  d.file = origin.file;
  d.summary = std::move(summary);
  d.detail = std::move(detail);
  std::string text, why;
  // Read as the loader read it (a byte order mark dropped), so that the
  // column counts as the compiler counted it.
  // A file gone since (or never on disk: a script compiled from memory)
  // keeps its place in the name, without an echo.
  auto unechoed = [&] {
    d.file = origin.text();
    return d;
  };
  if (origin.line == 0) return d;
  if (!read_script_file(origin.file, text, why) || !prepare_script_text(text).empty())
    return unechoed();
  const SourceFile f(origin.file, origin.file, std::move(text));
  if (origin.line > f.line_starts.size()) return unechoed();
  d.line = origin.line;
  d.column = origin.column;
  d.length = origin.length > 0 ? origin.length : 1;
  d.source_line = std::string(f.line_text(origin.line));
  return d;
}

std::string summary_line(uint32_t errors, uint32_t warnings) {
  std::string summary;
  if (errors > 0) append_count(summary, errors, "error");
  if (warnings > 0) {
    if (!summary.empty()) summary += ", ";
    append_count(summary, warnings, "warning");
  }
  return summary.empty() ? summary : cat(summary, "\n");
}

std::string CompileResult::render() const {
  std::string out;
  uint32_t warnings = 0;
  for (const Diagnostic& d : diagnostics) {
    out += d.render();
    if (d.severity == Severity::kWarning) ++warnings;
  }
  return out + summary_line(error_count, warnings);
}

}  // namespace vfix::dsl
