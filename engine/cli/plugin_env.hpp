// Finding and loading plugins for a subcommand: the bundled directory, then
// VFIX_PLUGIN_PATH, then each --plugins DIR. Refusals are kept for the report.
#pragma once

#include <string>
#include <vector>

#include "plugin/registry.hpp"

namespace vfix::cli {

using plugin::Registry;

// [main] Scan the search path into `registry`.
void load_plugins(Registry& registry, const std::vector<std::string>& extra_dirs);

// [main] Print every refusal to stderr, one line each.
void print_refusals(const Registry& registry);

}  // namespace vfix::cli
