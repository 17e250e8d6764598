// Where every stage sends its messages. Keeps the first `max_errors` errors
// (and the warnings among them), counts the rest, and orders them by source
// position at the end, so stages may report in whatever order they check.
// Its messages become compile.hpp's Diagnostics in compile.cpp; this header
// stays light (compile.hpp brings in the model library).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dsl/source.hpp"

namespace vfix::dsl {

struct Message {
  bool warning = false;
  std::string file;
  uint32_t line = 0;  // 0: about the file as a whole
  uint32_t column = 0;
  uint32_t length = 1;
  std::string summary;
  std::string detail;
  std::string source_line;
};

class Reporter {
 public:
  Reporter(const SourceSet& sources, uint32_t max_errors)
      : sources_(sources), max_errors_(max_errors) {}

  void error(Span at, std::string summary, std::string detail = {});
  void warning(Span at, std::string summary, std::string detail = {});
  // A message about a file as a whole (one that cannot be read, a scene
  // without a master): no line, no caret.
  void error_in_file(std::string file, std::string summary, std::string detail = {});

  uint32_t error_count() const { return errors_; }
  // False once the limit is reached: callers may skip costly details.
  bool keeping() const { return errors_ < max_errors_; }

  // In source order: by file (in the order read), then position; messages
  // about a whole file last.
  std::vector<Message> take();

 private:
  struct Entry {
    Message m;
    uint32_t file_order;
    uint32_t offset;
    uint64_t seq;
  };
  void add(bool warning, Span at, std::string summary, std::string detail);

  const SourceSet& sources_;
  uint32_t max_errors_;
  uint32_t errors_ = 0;
  std::vector<Entry> entries_;
};

}  // namespace vfix::dsl
