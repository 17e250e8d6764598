// `vfix run`'s scene flags as a SceneSpec, so that the command line and a
// script go through one builder (scene/scene_build.hpp):
//   --master/--slave NAME     the devices (sim_master, sim_slave; --slave none)
//   --model/--curve NAME=FILE the models (model::parse_surface_spec/_curve_spec)
//   --fixture NAME...         fixtures, one leaf each, combined by --combine
//                             (sum or priority) into one node
//   --behavior NAME...        one mode each, named after its plugin, rendering
//                             that node; the first is the start mode
//   --switch T=NAME           a rule: at T s (a TimerEvent) switch to NAME
//   --set plugin.param=value  ParamSet::parse_assignment, read back typed
//   --ramp, --watchdog, --rate
// Origins are empty: the command line.
//
// [main]
#pragma once

#include <optional>
#include <string>

#include "cli/args.hpp"
#include "plugin/registry.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::cli {

// The spec, or nullopt and a usage error naming the flag ("no fixture plugin
// named 'wal' (did you mean 'wall'?)", "--switch 'soon=x': 'soon' is not a
// time in seconds"). Plugins are resolved in `registry` to parse --set
// against their schemas.
std::optional<SceneSpec> spec_from_flags(const Args& args, const plugin::Registry& registry,
                                         std::string* error);

// The flags that describe a scene or its loop (what a script says instead),
// without "--".
const std::vector<std::string>& scene_flag_names();

}  // namespace vfix::cli
