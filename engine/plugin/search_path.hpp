// Where plugins are looked for. Main thread.
#pragma once

#include <filesystem>
#include <vector>

namespace vfix::plugin {

// In order: the bundled plugins (exe_dir/../plugins in a build tree, or
// exe_dir/../lib/vfix/plugins when installed, whichever exists first), then
// each entry of `env_value` (VFIX_PLUGIN_PATH, colon-separated, may be null;
// empty entries skipped), then `extra` (--plugins DIR, in the order given).
// A directory listed twice is kept at its first place only, so that a scan
// does not refuse every plugin in it as a duplicate of itself.
std::vector<std::filesystem::path> plugin_search_path(
    const std::filesystem::path& exe_dir, const char* env_value,
    const std::vector<std::filesystem::path>& extra);

// The directory of the running executable (/proc/self/exe); empty if unknown.
std::filesystem::path executable_dir();

// The shipped assets (the reference phantom and its curve):
// exe_dir/../share/vfix/assets, in a build tree and installed alike; the
// VFIX_ASSET_DIR environment variable, when set and non-empty, wins.
std::filesystem::path asset_dir();

}  // namespace vfix::plugin
