// Shared by the plugin tests: where the test plugins are, temporary
// directories, and an operator-new counter for "this path does not allocate".
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace vfix::plugin::test {

// $VFIX_TEST_PLUGIN_DIR, set by ctest (tests/CMakeLists.txt).
inline std::filesystem::path plugin_dir() {
  const char* d = std::getenv("VFIX_TEST_PLUGIN_DIR");
  EXPECT_NE(d, nullptr) << "VFIX_TEST_PLUGIN_DIR is not set; run through ctest";
  return d != nullptr ? std::filesystem::path(d) : std::filesystem::path("/nonexistent");
}
inline std::filesystem::path good_dir() { return plugin_dir() / "good"; }
inline std::filesystem::path broken_dir() { return plugin_dir() / "broken"; }
inline std::filesystem::path good(const char* file) { return good_dir() / file; }
inline std::filesystem::path broken(const char* file) { return broken_dir() / file; }

// A fresh directory, removed with its contents at scope end.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "vfix-test-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) ADD_FAILURE() << "mkdtemp failed";
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Counts operator new calls made by this thread while armed (alloc_counter.cpp
// replaces the global operator new).
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long count() const;
};

}  // namespace vfix::plugin::test
