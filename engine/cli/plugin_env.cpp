#include "cli/plugin_env.hpp"

#include <cstdio>
#include <cstdlib>

#include "plugin/search_path.hpp"

namespace vfix::cli {

std::vector<std::filesystem::path> load_plugins(
    Registry& registry, const std::vector<std::string>& extra_dirs,
    const std::vector<std::filesystem::path>& script_dirs) {
  std::vector<std::filesystem::path> extra(extra_dirs.begin(), extra_dirs.end());
  extra.insert(extra.end(), script_dirs.begin(), script_dirs.end());
  // plugin_search_path drops a directory named twice: scanning it again
  // would refuse every plugin in it as a duplicate of itself.
  std::vector<std::filesystem::path> dirs =
      plugin::plugin_search_path(plugin::executable_dir(), std::getenv("VFIX_PLUGIN_PATH"), extra);
  for (const auto& dir : dirs) registry.scan_directory(dir);
  return dirs;
}

std::size_t scan_new_dirs(Registry& registry, std::vector<std::filesystem::path>& scanned,
                          const std::vector<std::filesystem::path>& dirs) {
  const std::size_t before = registry.refusals().size();
  // The search path with the new ones last; what it keeps beyond `scanned`
  // are directories not seen yet.
  std::vector<std::filesystem::path> all =
      plugin::plugin_search_path({}, nullptr, [&] {
        std::vector<std::filesystem::path> v = scanned;
        v.insert(v.end(), dirs.begin(), dirs.end());
        return v;
      }());
  for (std::size_t i = scanned.size(); i < all.size(); ++i) {
    registry.scan_directory(all[i]);
    scanned.push_back(all[i]);
  }
  return registry.refusals().size() - before;
}

void print_refusals(const Registry& registry, std::size_t first) {
  const auto& refusals = registry.refusals();
  for (std::size_t i = first; i < refusals.size(); ++i)
    std::fprintf(stderr, "vfix: refused %s\n", refusals[i].line().c_str());
}

}  // namespace vfix::cli
