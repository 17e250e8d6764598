// Opening one plugin library: ELF check, dlopen, the entry (ABI 2's
// vfix_get_entry, or ABI 1's vfix_plugin_entry through the adapter), init,
// the factory, and each plugin's descriptor, table and schema.
// Main thread (dlopen runs the library's static constructors).
#pragma once

#include <vfix/abi.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vfix::plugin {

namespace abi1 {
class Adapter;
}

// One dlopen handle (RTLD_NOW | RTLD_LOCAL), closed when the last owner goes.
// The Registry holds one reference per plugin and every instance created from
// it holds another, so no plugin code is unmapped while an instance exists,
// whichever of the Registry and the instances is destroyed first. The
// entry's deinit runs right before the close, once init has succeeded.
class Library {
 public:
  // nullptr and "cannot load: <dlerror>" in `reason` on failure.
  static std::shared_ptr<Library> open(const std::filesystem::path& file, std::string* reason);
  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  void* symbol(const char* name) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  friend struct LibraryAccess;
  Library(void* handle, std::filesystem::path file);
  void* handle_;
  std::filesystem::path file_;
  const vfix_entry* entry_ = nullptr;  // set once init has returned true
  std::unique_ptr<abi1::Adapter> legacy_;
};

// nullopt when `file` starts like a shared library; otherwise why not
// ("not a shared library (no ELF header)"). Read before dlopen so that a
// stray text file gets a plain answer instead of a loader error.
std::optional<std::string> check_shared_library_file(const std::filesystem::path& file);

// One plugin of a library's factory, checked.
struct LoadedPlugin {
  const vfix_plugin_descriptor* desc;  // static in the library (or its adapter)
  const vfix_plugin_factory* factory;
  uint32_t index;                      // in the factory
  const void* api;  // the kind's table: vfix_fixture_api, vfix_device_api, vfix_behavior_api
};

struct LoadedLibrary {
  std::shared_ptr<const Library> library;
  vfix_version abi{};  // what the library was built against (1.x: adapted)
  std::vector<LoadedPlugin> plugins;
  // The plugins of the factory refused, one reason each, naming the plugin
  // ("plugin #1 'wall': version '1.0' is not ..."); the others still load.
  std::vector<std::string> refused;
};

// Everything about one file short of registering its plugins (duplicates
// are the Registry's business). nullopt and one reason, without the file
// name, when the library itself is refused (or none of its plugins loads);
// the library is closed again then.
std::optional<LoadedLibrary> load_library(const std::filesystem::path& file, std::string* reason);

// "2.0.0", "1.x".
std::string version_text(const vfix_version& v);

}  // namespace vfix::plugin
