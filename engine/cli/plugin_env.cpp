#include "cli/plugin_env.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "plugin/search_path.hpp"

namespace vfix::cli {

void load_plugins(Registry& registry, const std::vector<std::string>& extra_dirs) {
  std::vector<std::filesystem::path> extra(extra_dirs.begin(), extra_dirs.end());
  for (const auto& dir :
       plugin::plugin_search_path(plugin::executable_dir(), std::getenv("VFIX_PLUGIN_PATH"), extra)) {
    registry.scan_directory(dir);
  }
}

void print_refusals(const Registry& registry) {
  for (const auto& r : registry.refusals()) std::fprintf(stderr, "vfix: refused %s\n", r.line().c_str());
}

}  // namespace vfix::cli
