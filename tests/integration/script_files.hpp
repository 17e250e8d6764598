// Example scripts in a scratch directory, for the tests of `vfix check` and
// `vfix run SCRIPT`.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "run_vfix.hpp"

namespace vfix::test {

namespace fs = std::filesystem;

inline const std::string kScripts = VFIX_SCRIPTS;

inline std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::trunc);
  out << text;
}

inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in the script";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// An example script moved to a scratch directory: its include made absolute,
// so that the shared phantom (and the assets it names) still resolve.
inline fs::path scratch_copy(const std::string& name, const std::string& as) {
  // Per process: other test executables (and other checkouts) share /tmp.
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("vfix-script-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / as;
  write(out, replaced(read(kScripts + "/" + name), "include \"common/phantom.vfx\"",
                      "include \"" + kScripts + "/common/phantom.vfx\""));
  return out;
}

}  // namespace vfix::test
