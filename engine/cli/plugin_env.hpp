// Finding and loading plugins for a subcommand: the bundled directory, then
// VFIX_PLUGIN_PATH, then each --plugins DIR (then, for a script, its
// `plugins "dir"` statements). Refusals are kept for the report.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "plugin/registry.hpp"

namespace vfix::cli {

using plugin::Registry;

// [main] Scan the search path into `registry`; the directories scanned
// (each once, whatever spelling named it).
std::vector<std::filesystem::path> load_plugins(
    Registry& registry, const std::vector<std::string>& extra_dirs,
    const std::vector<std::filesystem::path>& script_dirs = {});

// [main] Scan those of `dirs` not yet in `scanned` (a reloaded script's new
// `plugins` statements), adding them; how many refusals that added.
std::size_t scan_new_dirs(Registry& registry, std::vector<std::filesystem::path>& scanned,
                          const std::vector<std::filesystem::path>& dirs);

// [main] Print every refusal to stderr, one line each (from the `first`).
void print_refusals(const Registry& registry, std::size_t first = 0);

}  // namespace vfix::cli
