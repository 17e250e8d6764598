// What `vfix plugins [--json]` prints: the loaded plugins with their
// parameter schemas, then the refused files with their reasons. Main thread.
#pragma once

#include "core/json_writer.hpp"
#include "plugin/registry.hpp"

#include <string>
#include <vector>

namespace vfix::plugin {

// A table of kind, name, version and file; per plugin its description and
// each parameter's type, unit, default, [min, max], runtime flag and doc;
// then "refused (N):" and one "file: reason" line each. Ends with '\n'.
std::string format_plugins_text(const Registry& registry);

// `vfix plugins NAME...`: only these plugins' blocks (description and
// parameter table, as above), one blank line between two; no summary table,
// no refusals. Ends with '\n'.
std::string format_plugins_text(const std::vector<const PluginEntry*>& only);

// One object: {"abi_version", "plugins": [{kind, name, version, description,
// file, parameters: [{name, type, unit, default, min, max, runtime, doc}]}],
// "refusals": [{file, reason}]}. min and max are null where a type has no
// range; a vec3 default is an array of three numbers.
void write_plugins_json(JsonWriter& json, const Registry& registry);
// The same object with only these plugins in "plugins" (refusals as above).
void write_plugins_json(JsonWriter& json, const Registry& registry,
                        const std::vector<const PluginEntry*>& only);

}  // namespace vfix::plugin
