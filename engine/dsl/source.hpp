// The texts a compilation reads (the script and its includes), and positions
// in them. A Span is three integers, so tokens and syntax nodes carry them
// freely; line and column are computed only when a message needs them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace vfix::dsl {

// Bytes [begin, end) of source `file` (an index into a SourceSet).
struct Span {
  uint32_t file = 0;
  uint32_t begin = 0;
  uint32_t end = 0;
};

// Spans from the first to the last (same file).
inline Span join(Span a, Span b) { return Span{a.file, a.begin, b.end > a.end ? b.end : a.end}; }

struct Position {
  uint32_t line = 0;    // 1-based
  uint32_t column = 0;  // 1-based, in code points
};

struct SourceFile {
  std::string display;             // the name messages use
  std::filesystem::path absolute;  // lexically normal; identity for include cycles
  std::string text;
  bool included = false;              // read by an include (not the main script)
  std::vector<uint32_t> line_starts;  // byte offset of each line's first byte

  SourceFile(std::string display_name, std::filesystem::path abs, std::string contents);

  Position position(uint32_t offset) const;
  // The line's text without its newline (nor a '\r' before it).
  std::string_view line_text(uint32_t line) const;
  // Characters of [begin, end) on begin's line, at least 1.
  uint32_t span_length(uint32_t begin, uint32_t end) const;
  std::string_view slice(Span s) const;
};

// Owns the files; a file's text never moves once added, so views into it
// stay valid for the whole compilation.
class SourceSet {
 public:
  uint32_t add(std::string display, std::filesystem::path absolute, std::string text);
  const SourceFile& operator[](uint32_t i) const { return *files_[i]; }
  SourceFile& at(uint32_t i) { return *files_[i]; }
  uint32_t size() const { return static_cast<uint32_t>(files_.size()); }
  std::string_view slice(Span s) const { return files_[s.file]->slice(s); }
  // "4:18", or "common/phantom.vfx:4:18" when `s` is not in `from_file`.
  std::string where(Span s, uint32_t from_file) const;
  // "line 4", or "common/phantom.vfx:4" when `s` is not in `from_file`.
  std::string where_line(Span s, uint32_t from_file) const;

 private:
  std::vector<std::unique_ptr<SourceFile>> files_;
};

// Code points in `s` (continuation bytes are not counted; invalid UTF-8
// counts one per stray byte).
uint32_t count_code_points(std::string_view s);

// One code point at `s[i]`: its value and byte length, or -1 and length 1
// for a byte that does not begin a well-formed UTF-8 sequence.
struct Decoded {
  int32_t cp;
  uint32_t len;
};
Decoded decode_utf8(std::string_view s, std::size_t i);

// Readies a script's bytes (the main script's and each include's, in the
// loader): drops a UTF-8 byte order mark, so that columns count from the
// first visible character. Returns why the bytes are not a UTF-8 script
// ("the file is UTF-16 (little-endian); save it as UTF-8"), or "".
// UTF-16 and UTF-32 are named from their byte order mark or, without one,
// from a NUL in every other byte (what ASCII text saved as UTF-16 looks like).
std::string prepare_script_text(std::string& text);

// `s` as it may be echoed to a terminal: control characters, invisible and
// bidirectional format characters and bytes that are not UTF-8 escaped
// (`\0`, `\r`, `\x1B`, `\u{202E}`, `\xFF`); tabs kept, and line breaks when
// `keep_newlines` (a message's detail may have several lines). A NUL thus
// never reaches a C string (a report printed with "%s" would stop there).
std::string printable(std::string_view s, bool keep_newlines = false);

}  // namespace vfix::dsl
