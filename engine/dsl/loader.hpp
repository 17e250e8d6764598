// A script and its includes to one list of statements, in the order an
// include splices them. Reads files; detects include cycles; includes a file
// reached twice along different paths (a diamond) once, at its first include.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dsl/ast.hpp"
#include "dsl/reporter.hpp"

namespace vfix::dsl {

// Scripts and includes larger than this are refused (offsets are 32-bit,
// and no scene needs megabytes of text).
inline constexpr std::size_t kMaxScriptBytes = std::size_t{16} << 20;
// Includes within includes deeper than this are an error.
inline constexpr uint32_t kMaxIncludeDepth = 32;

struct MainScript {
  std::string display;                   // the name messages use
  std::optional<std::string_view> text;  // in memory; nullopt: read `display`
};

// Adds every file read to `sources` (the main script is source 0 unless it
// could not be read, which is reported without a position). `reporter` may
// be null.
std::vector<Stmt> load_program(SourceSet& sources, Reporter* reporter, const MainScript& main);

// Reads a regular file of at most kMaxScriptBytes; false and the reason.
bool read_script_file(const std::filesystem::path& path, std::string& out, std::string& why);

// `path` made absolute and lexically normal; as given when that fails.
std::filesystem::path absolute_normal(const std::filesystem::path& path);

// `written` (a path in a script) relative to the directory of the file that
// names it, lexically normal: absolute when the file's path is.
std::filesystem::path relative_to(const SourceFile& file, std::string_view written);

}  // namespace vfix::dsl
