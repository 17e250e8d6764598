// The plugins this process has loaded, by kind and name, and the files it
// refused with the reason for each. Main thread only.
#pragma once

#include "plugin/loader.hpp"

#include <vfix/abi.h>

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace vfix::plugin {

struct Refusal {
  std::string file;
  std::string reason;
  std::string line() const;  // "file: reason"
};

struct PluginEntry {
  std::filesystem::path file;
  const vfix_plugin_descriptor* desc;  // static in the library (or its ABI 1 adapter)
  vfix_kind kind;
  const void* api;  // the kind's table: vfix_fixture_api, vfix_device_api, vfix_behavior_api
  const vfix_plugin_factory* factory;  // creates and destroys instances
  uint32_t index;                      // the plugin's in the factory
  vfix_version abi;                    // the library's; major 1: adapted
  // Keeps the code above mapped. Instances copy it; see Library.
  std::shared_ptr<const Library> library;
};

// Ownership: the Registry owns one reference to each loaded library; every
// FixtureInstance / DeviceInstance takes another. A library is dlclosed when
// the last of them is gone, so destroying the Registry while instances run is
// safe; the PluginEntry pointers it handed out are not valid after that.
class Registry {
 public:
  Registry() = default;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;
  // Entries live on the heap: their addresses survive a move.
  Registry(Registry&&) noexcept = default;
  Registry& operator=(Registry&&) noexcept = default;

  // Loads every "*.so" regular file (or link to one; a dangling link is
  // refused) directly in `dir`, in name order so that which of two
  // duplicates wins is reproducible. An unreadable directory is recorded as a
  // refusal of the directory.
  void scan_directory(const std::filesystem::path& dir);

  // Loads every plugin of one library; false (and one refusal per plugin,
  // or one for the library) when anything was refused. A refusal never
  // affects the plugins already loaded or loaded later, nor the library's
  // other plugins.
  bool load_file(const std::filesystem::path& file);

  const std::vector<Refusal>& refusals() const { return refusals_; }

  const PluginEntry* find(vfix_kind kind, std::string_view name) const;

  // Sorted by kind, then name.
  std::vector<const PluginEntry*> entries() const;

  // Names of `kind` close to `name`, best first, for "did you mean".
  std::vector<std::string> suggest(vfix_kind kind, std::string_view name) const;

 private:
  void refuse(const std::filesystem::path& file, std::string reason);

  std::vector<std::unique_ptr<PluginEntry>> entries_;  // stable addresses for find()
  std::vector<Refusal> refusals_;
};

}  // namespace vfix::plugin
