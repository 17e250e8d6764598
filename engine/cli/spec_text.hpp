// A SceneSpec in words: `vfix check`'s summary of a compiled script (text
// and JSON) and the readable form of a rule that `vfix run`'s report gives.
// Values are printed in SI with the plugin schema's unit when `registry`
// knows the plugin.
//
// [main]
#pragma once

#include <string>

#include "core/json_writer.hpp"
#include "plugin/registry.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::cli {

// "on pedal(master, coag) in follow -> scan", "on force(slave) > 3 N -> free",
// "on timer(6 s) -> autonomous_scan", "on done(scan) -> update(surface, path,
// from: scan) -> follow".
std::string rule_text(const RuleSpec& rule);

// `registry` may be null (no units then).
std::string format_spec_text(const SceneSpec& spec, const plugin::Registry* registry);
void write_spec_json(JsonWriter& w, const SceneSpec& spec, const plugin::Registry* registry);

}  // namespace vfix::cli
