// A device's optional scene check ("vfix.device-check/1",
// <vfix/device_check.h>): finding the table, validating it for the loader,
// and calling it with the host's guarantees (a bounded, NUL-terminated
// reason whatever the plugin wrote). Main thread.
#pragma once

#include <vfix/abi.h>
#include <vfix/device_check.h>

#include <optional>
#include <string>

namespace vfix::plugin {

struct PluginEntry;

// What `factory` hands out for plugin `index` under VFIX_DEVICE_CHECK_INTERFACE
// (NULL: none), asked only of a device of an ABI 2 library: an ABI 1 library
// predates the id.
const void* query_device_check(const vfix_plugin_factory& factory, uint32_t index, uint32_t kind,
                               uint32_t abi_major);

// Why the loader refuses a table get_interface returned ("vfix.device-check/1:
// check_scene is null"), or nullopt when it is usable.
std::optional<std::string> device_check_problem(const void* table);

// The table of a registered plugin, or null (not a device, no table).
const vfix_device_check_api* device_check_of(const PluginEntry& entry);

// Calls the plugin's check_scene with `values` (the descriptor's param_count
// of them, in schema order) and `buttons_used`. nullopt when the device
// accepts (or has no check); otherwise its reason, never empty.
std::optional<std::string> check_device_scene(const PluginEntry& entry,
                                              const vfix_param_value* values,
                                              uint32_t buttons_used);

}  // namespace vfix::plugin
