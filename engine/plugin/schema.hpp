// Checks of a plugin descriptor against ABI 1 and the schema rules, run by
// the loader before a plugin is registered. Main thread.
#pragma once

#include <vfix/abi.h>

#include <optional>
#include <string>
#include <vector>

namespace vfix::plugin {

// The ABI version and descriptor size, the only fields that may be read
// before they are known to be there. nullopt when this vfix can read the rest;
// otherwise the reason ("ABI version 7 is not supported (this vfix speaks 1)").
// A larger struct_size is accepted: a newer 1.x descriptor begins with ours.
std::optional<std::string> check_abi(const vfix_plugin_descriptor& d);

// Every problem of the descriptor, one sentence each naming the field
// ("version '1.0' is not a semantic version (MAJOR.MINOR.PATCH)",
// "parameter 'stiffness': default 9000 is outside [0, 5000]"); empty when the
// plugin may be registered. Calls d.get_interface, nothing else of the plugin.
std::vector<std::string> validate_descriptor(const vfix_plugin_descriptor& d);

}  // namespace vfix::plugin
