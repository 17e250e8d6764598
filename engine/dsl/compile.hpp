// The DSL's one entry point: a script (and its includes) to a SceneSpec, or
// every error of it. Lexer, parser, checker and compiler live beside this
// file; nothing outside engine/dsl/ sees a token or a syntax tree.
//
// Main thread (or any one thread at a time): compiling reads files and
// allocates. The checks use the plugins' parameter schemas from `registry`,
// so a script is checked against the plugins that will run it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "plugin/registry.hpp"
#include "scene/scene_spec.hpp"
#include "scene/study_spec.hpp"

namespace vfix::dsl {

enum class Severity : uint8_t { kError, kWarning, kNote };

// One message about a span of a source. Rendered as
//   file:line:col: error: summary
//     <the source line>
//     <spaces>^~~~ (a caret under the span, tildes to its end on that line)
//   <detail sentence, if any>
// Lines and columns are 1-based; columns count characters (UTF-8 code
// points), not bytes, so the caret lines up under non-ASCII text.
struct Diagnostic {
  Severity severity = Severity::kError;
  std::string file;       // as the user named it (the include's text made relative)
  uint32_t line = 0;      // 0: no position (e.g. a file that cannot be read)
  uint32_t column = 0;
  uint32_t length = 1;    // characters under the caret, at least 1
  std::string summary;    // "unknown fixture plugin 'surface_follow'"
  std::string detail;     // "did you mean 'surface_following'?" / "expected a stiffness (N/m)"
  std::string source_line;  // the line's text, without its newline
  std::string render() const;
};

// [main] A message about a place of a script that a step after the
// compiler found (building the scene: a mesh that does not parse, a
// parameter value a plugin refuses), in the DSL's format: `origin` as the
// compiler recorded it, the source line read again from origin.file (when
// it can no longer be read, the message has no echo), the caret under
// origin.length characters.
Diagnostic diagnostic_at(const SpecOrigin& origin, Severity severity, std::string summary,
                         std::string detail = {});

struct CompileOptions {
  // How many errors to collect before giving up (the rest are counted).
  uint32_t max_errors = 50;
  // Whether the files mesh() and curve() name must exist and be readable
  // regular files (so that `vfix check` catches a mistyped asset path, not
  // only `vfix run`). Off for tests of the language on made-up paths.
  bool check_files = true;
};

struct CompileResult {
  std::optional<SceneSpec> spec;        // set when there is no error
  // A script with a `study` statement: its design (docs/study.md), beside
  // the trial scene in `spec`; set when there is no error.
  std::optional<StudySpec> study;
  std::vector<Diagnostic> diagnostics;  // errors and warnings, in source order per file
  uint32_t error_count = 0;
  bool ok() const { return spec.has_value(); }
  // Every diagnostic rendered, then "N errors" / "N warnings" when any.
  std::string render() const;
};

// [any] The summary line render() ends with ("2 errors, 1 warning\n"), for
// a caller that adds diagnostics of its own after the compiler's (`vfix
// check`, building the scene): one summary for all. Empty when both are 0.
std::string summary_line(uint32_t errors, uint32_t warnings);

// `registry` must already hold the plugins the script names: the compiler
// loads nothing. A caller that honours the script's `plugins "dir"`
// statements scans needed_plugin_dirs(script) into the registry first.
// Paths in the script are relative to the file that names them.
CompileResult compile_file(const std::filesystem::path& script, const plugin::Registry& registry,
                           const CompileOptions& options = {});

// The same from text in memory; `name` stands for the file in messages and
// is the base for relative paths (its parent directory). Includes are read
// from disk. The fuzz target's entry.
CompileResult compile_text(std::string_view text, const std::filesystem::path& name,
                           const plugin::Registry& registry, const CompileOptions& options = {});

// The `plugins "dir"` statements of a script and its includes, as absolute
// paths, found without checking anything else, so that a caller can load
// them into the registry and then compile. Unreadable files give no dirs
// (compile_file reports them).
std::vector<std::filesystem::path> needed_plugin_dirs(const std::filesystem::path& script);

}  // namespace vfix::dsl
