// The whole run: every plugin file through every selected check, each in
// its own child process, descriptor-valid first (what it learns, the kind,
// decides which checks apply).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "conform/check.hpp"
#include "conform/options.hpp"
#include "conform/reference.hpp"
#include "conform/result.hpp"

namespace vfix::conform {

struct CheckOutcome {
  const Check* check;
  CheckResult result;
  bool applies = true;  // false: SKIP because the check is not for this kind of plugin
};

struct PluginReport {
  std::filesystem::path file;
  uint32_t index = 0;   // the plugin's in its library's factory order
  std::string name;     // from the descriptor; the file's stem when it did not load
  std::string kind;     // "fixture", "behavior", "device", or "" when unknown
  std::string version;
  std::vector<CheckOutcome> outcomes;
};

struct Report {
  Options options;
  std::filesystem::path mesh_file, curve_file;
  Vec3 origin_probe = Vec3::Zero();  // m
  std::size_t sharp_edges = 0;
  bool count_allocations = false, count_locks = false, count_throws = false;
  std::vector<PluginReport> plugins;
  double seconds = 0;

  int count(Status s) const;
  // 0: everything PASS or SKIP (and WARN below --strict); 1: otherwise.
  int exit_code() const;
};

// After each check, for progress output; may be empty.
using Progress = std::function<void(const PluginReport&, const CheckOutcome&)>;

Report run_suite(const std::vector<std::filesystem::path>& files, const Options& options,
                 const Reference& ref, const Progress& progress = {});

}  // namespace vfix::conform
