#include "plugin/search_path.hpp"

#include <cstdlib>

#include <string_view>

#ifndef VFIX_INSTALL_PLUGINDIR
#define VFIX_INSTALL_PLUGINDIR "lib/vfix/plugins"
#endif

namespace vfix::plugin {
namespace {

std::filesystem::path identity(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
  if (ec) c = p.lexically_normal();
  // "/a/" and "/a" are the same directory.
  return c.has_filename() ? c : c.parent_path();
}

}  // namespace

std::vector<std::filesystem::path> plugin_search_path(
    const std::filesystem::path& exe_dir, const char* env_value,
    const std::vector<std::filesystem::path>& extra) {
  std::vector<std::filesystem::path> candidates;
  if (!exe_dir.empty()) {
    // GNUInstallDirs may give lib64/ or lib/<triplet>/; the build knows which.
    for (const char* rel : {"plugins", VFIX_INSTALL_PLUGINDIR, "lib/vfix/plugins"}) {
      const std::filesystem::path p = (exe_dir / ".." / rel).lexically_normal();
      std::error_code ec;
      if (std::filesystem::is_directory(p, ec)) {
        candidates.push_back(p);
        break;
      }
    }
  }
  if (env_value != nullptr) {
    std::string_view rest(env_value);
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      const std::string_view entry = rest.substr(0, colon);
      if (!entry.empty()) candidates.emplace_back(entry);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  candidates.insert(candidates.end(), extra.begin(), extra.end());

  std::vector<std::filesystem::path> out;
  std::vector<std::filesystem::path> seen;
  for (const std::filesystem::path& p : candidates) {
    std::filesystem::path id = identity(p);
    bool dup = false;
    for (const auto& s : seen) dup = dup || s == id;
    if (dup) continue;
    seen.push_back(std::move(id));
    out.push_back(p);
  }
  return out;
}

std::filesystem::path executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

std::filesystem::path asset_dir() {
  if (const char* env = std::getenv("VFIX_ASSET_DIR"); env != nullptr && env[0] != '\0')
    return std::filesystem::path(env);
  return executable_dir().parent_path() / "share" / "vfix" / "assets";
}

}  // namespace vfix::plugin
