// Checks of a plugin descriptor against the ABI and the schema rules, run by
// the loader before a plugin is registered. Main thread.
#pragma once

#include <vfix/abi.h>

#include <optional>
#include <string>
#include <vector>

namespace vfix::plugin {

// Every problem of one plugin's descriptor and its kind's table `api` (what
// the factory's get_interface returned for interface_id(kind, abi_major),
// NULL when nothing), one sentence each naming the field ("version '1.0' is
// not a semantic version (MAJOR.MINOR.PATCH)", "parameter 'stiffness':
// default 9000 is outside [0, 5000]"); empty when the plugin may be
// registered. Reads only the descriptor and the table.
std::vector<std::string> validate_descriptor(const vfix_plugin_descriptor& d, const void* api,
                                             uint32_t abi_major = VFIX_ABI_VERSION_MAJOR);

}  // namespace vfix::plugin
