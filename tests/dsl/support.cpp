#include "support.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace vfix::dsl::test {

const plugin::Registry& bundled_plugins() {
  static const plugin::Registry* registry = [] {
    auto* r = new plugin::Registry;
    r->scan_directory(VFIX_BUILD_PLUGIN_DIR);
    return r;
  }();
  return *registry;
}

std::filesystem::path source_dir() { return VFIX_SOURCE_DIR; }

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::filesystem::path& p, std::string_view text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

CompileResult compile(std::string_view text, std::string_view name) {
  // The language on made-up asset paths: whether they exist is the
  // concern of the file tests (compiler_test's AssetFilesMustExist).
  CompileOptions options;
  options.check_files = false;
  return compile_text(text, source_dir() / "scripts" / name, bundled_plugins(), options);
}

ScopedCwd::ScopedCwd(const std::filesystem::path& dir) : saved_(std::filesystem::current_path()) {
  std::filesystem::current_path(dir);
}
ScopedCwd::~ScopedCwd() { std::filesystem::current_path(saved_); }

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "vfix-dsl-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}
TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}
std::filesystem::path TempDir::write(const std::string& name, std::string_view text) const {
  const std::filesystem::path p = path_ / name;
  std::filesystem::create_directories(p.parent_path());
  write_file(p, text);
  return p;
}

}  // namespace vfix::dsl::test
