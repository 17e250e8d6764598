#include "dsl/reporter.hpp"

#include <algorithm>
#include <limits>

namespace vfix::dsl {

void Reporter::add(bool warning, Span at, std::string summary, std::string detail) {
  if (!warning) ++errors_;
  // Warnings are kept while errors are: past the limit nothing is shown.
  if (errors_ > max_errors_ || (warning && errors_ >= max_errors_)) return;
  const SourceFile& f = sources_[at.file];
  const Position p = f.position(at.begin);
  Message m;
  m.warning = warning;
  m.file = f.display;
  m.line = p.line;
  m.column = p.column;
  m.length = f.span_length(at.begin, at.end);
  m.summary = std::move(summary);
  m.detail = std::move(detail);
  m.source_line = std::string(f.line_text(p.line));
  entries_.push_back(Entry{std::move(m), at.file, at.begin, entries_.size()});
}

void Reporter::error(Span at, std::string summary, std::string detail) {
  add(false, at, std::move(summary), std::move(detail));
}

void Reporter::warning(Span at, std::string summary, std::string detail) {
  add(true, at, std::move(summary), std::move(detail));
}

void Reporter::error_in_file(std::string file, std::string summary, std::string detail) {
  ++errors_;
  if (errors_ > max_errors_) return;
  Message m;
  m.file = std::move(file);
  m.summary = std::move(summary);
  m.detail = std::move(detail);
  constexpr uint32_t kLast = std::numeric_limits<uint32_t>::max();
  entries_.push_back(Entry{std::move(m), kLast, kLast, entries_.size()});
}

std::vector<Message> Reporter::take() {
  std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    if (a.file_order != b.file_order) return a.file_order < b.file_order;
    if (a.offset != b.offset) return a.offset < b.offset;
    return a.seq < b.seq;
  });
  std::vector<Message> out;
  out.reserve(entries_.size());
  for (Entry& e : entries_) out.push_back(std::move(e.m));
  entries_.clear();
  return out;
}

}  // namespace vfix::dsl
