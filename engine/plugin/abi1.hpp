// Libraries built against ABI 1.x: one descriptor from `vfix_plugin_entry`,
// holding create, destroy and get_interface itself. The adapter turns it
// into an ABI 2 descriptor and a one-plugin factory, so the rest of the
// engine sees one shape. The per-kind tables are ABI 1's: fixtures and
// behaviours unchanged; a device answers "vfix.device/1" (lifecycle calls
// return 0 or non-zero, no cleanup or on_error: DeviceInstance knows).
// Main thread.
#pragma once

#include <vfix/abi.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace vfix::plugin::abi1 {

// ABI 1's descriptor, field for field (frozen: tests/plugins/abi1/include).
struct Descriptor {
  uint32_t abi_version;  // 1
  uint32_t struct_size;
  uint32_t kind;
  uint32_t param_count;
  const char* name;
  const char* version;
  const char* description;
  const vfix_param_desc* params;
  void* (*create)(const vfix_host* host, const vfix_param_value* values, char* error,
                  size_t error_size);
  void (*destroy)(void* instance);
  const void* (*get_interface)(const char* id);
};
using EntryFn = const Descriptor* (*)();

// nullopt when the descriptor's first two fields say this vfix can adapt
// it; otherwise why not, with how to rebuild.
std::optional<std::string> check(const Descriptor& d);

// The ABI 2 view of one ABI 1 descriptor. `factory` is the first member:
// the factory's functions find the adapter from the pointer they get.
class Adapter {
 public:
  explicit Adapter(const Descriptor* old);
  Adapter(const Adapter&) = delete;
  Adapter& operator=(const Adapter&) = delete;

  const vfix_plugin_factory* factory() const noexcept { return &factory_; }
  // What ABI 1 said of the functions, for the loader's refusal ("create is null").
  const Descriptor& old() const noexcept { return *old_; }

 private:
  static const Adapter& self(const vfix_plugin_factory* f) noexcept;
  static uint32_t count(const vfix_plugin_factory* f);
  static const vfix_plugin_descriptor* descriptor(const vfix_plugin_factory* f, uint32_t index);
  static void* create(const vfix_plugin_factory* f, uint32_t index, const vfix_host* host,
                      const vfix_param_value* values, char* error, size_t error_size);
  static void destroy(const vfix_plugin_factory* f, uint32_t index, void* instance);
  static const void* get_interface(const vfix_plugin_factory* f, uint32_t index, const char* id);

  vfix_plugin_factory factory_;  // first: see self()
  const Descriptor* old_;
  vfix_plugin_descriptor desc_;
};

}  // namespace vfix::plugin::abi1
