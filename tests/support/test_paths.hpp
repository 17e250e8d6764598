// Where a test finds the files of its checkout and its build tree.
//
// Tests name them by macros (VFIX_ASSETS_DIR, VFIX_BINARY, ...) declared
// with vfix_test_paths() in CMake. Each macro expands to
// ::vfix_test_paths::path("NAME"), looked up at run time in
// vfix-test-paths.txt, which CMake writes at the top of the build tree.
// Why not -DNAME="/abs/path": a path of this checkout in the compile flags
// makes every object depend on where the tree was cloned, and a fresh clone
// (CI clones afresh) could then never hit the compiler cache. This header is
// force-included (-include) by vfix_test_paths().
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace vfix_test_paths {

namespace detail {
inline std::map<std::string, std::string> load_test_paths() {
  std::map<std::string, std::string> paths;
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  for (; !ec && !dir.empty(); dir = dir.parent_path()) {
    const std::filesystem::path file = dir / "vfix-test-paths.txt";
    std::ifstream in(file);
    if (in) {
      std::string line;
      while (std::getline(in, line)) {
        const auto eq = line.find('=');
        if (eq != std::string::npos) paths[line.substr(0, eq)] = line.substr(eq + 1);
      }
      paths["\x01file"] = file.string();
      return paths;
    }
    if (dir == dir.root_path()) break;
  }
  return paths;
}
}  // namespace detail

// The path (or list of paths, ';'-separated) CMake recorded for `name`.
// Aborts with a message when the build tree has none: a test that cannot
// find its data must not pass.
inline const char* path(const char* name) {
  static const std::map<std::string, std::string> paths = detail::load_test_paths();
  const auto it = paths.find(name);
  if (it == paths.end()) {
    const auto file = paths.find("\x01file");
    std::fprintf(stderr, "vfix test: no path '%s' in %s (vfix_test_paths() declares it in CMake)\n",
                 name,
                 file == paths.end() ? "any vfix-test-paths.txt above this executable"
                                     : file->second.c_str());
    std::abort();
  }
  return it->second.c_str();
}

}  // namespace vfix_test_paths
