// What the DSL tests share: the bundled plugins (loaded once per process),
// the source tree, and a working directory set for the duration of a test
// (messages name files as the test passed them).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "dsl/compile.hpp"
#include "plugin/registry.hpp"

namespace vfix::dsl::test {

const plugin::Registry& bundled_plugins();
std::filesystem::path source_dir();
std::string read_file(const std::filesystem::path& p);
void write_file(const std::filesystem::path& p, std::string_view text);

// compile_text against the bundled plugins, the text standing for a file
// `name` in the source tree's scripts/ (so includes of common/ resolve).
CompileResult compile(std::string_view text, std::string_view name = "test.vfx");

// Changes the working directory, and back when destroyed.
class ScopedCwd {
 public:
  explicit ScopedCwd(const std::filesystem::path& dir);
  ~ScopedCwd();
  ScopedCwd(const ScopedCwd&) = delete;
  ScopedCwd& operator=(const ScopedCwd&) = delete;

 private:
  std::filesystem::path saved_;
};

// A fresh directory under the system's temporary one, removed when destroyed.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, std::string_view text) const;

 private:
  std::filesystem::path path_;
};

}  // namespace vfix::dsl::test
