// Opening one plugin file: ELF check, dlopen, entry point, ABI and schema.
// Main thread (dlopen runs the library's static constructors).
#pragma once

#include <vfix/abi.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace vfix::plugin {

// One dlopen handle (RTLD_NOW | RTLD_LOCAL), closed when the last owner goes.
// The Registry holds one reference per plugin and every instance created from
// it holds another, so no plugin code is unmapped while an instance exists,
// whichever of the Registry and the instances is destroyed first.
class Library {
 public:
  // nullptr and "cannot load: <dlerror>" in `reason` on failure.
  static std::shared_ptr<const Library> open(const std::filesystem::path& file,
                                             std::string* reason);
  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  void* symbol(const char* name) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  Library(void* handle, std::filesystem::path file) : handle_(handle), file_(std::move(file)) {}
  void* handle_;
  std::filesystem::path file_;
};

// nullopt when `file` starts like a shared library; otherwise why not
// ("not a shared library (no ELF header)"). Read before dlopen so that a
// stray text file gets a plain answer instead of a loader error.
std::optional<std::string> check_shared_library_file(const std::filesystem::path& file);

struct LoadedPlugin {
  std::shared_ptr<const Library> library;
  const vfix_plugin_descriptor* desc;
  const void* api;  // the kind's table: vfix_fixture_api or vfix_device_api
};

// Everything about one file short of registering it (duplicates are the
// Registry's business). nullopt and one reason, without the file name, when
// refused; the library is closed again then.
std::optional<LoadedPlugin> load_plugin(const std::filesystem::path& file, std::string* reason);

}  // namespace vfix::plugin
