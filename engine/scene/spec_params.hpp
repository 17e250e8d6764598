// A spec's typed parameter values (ParamValue) into a plugin's ParamSet, and
// back: the builder applies what a script or the command line set; the
// command line's --set text is parsed by ParamSet (its units, its messages)
// and read back as typed values, so both paths build the same SceneSpec.
//
// [main] Both allocate messages.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plugin/params.hpp"
#include "scene/scene_spec.hpp"

namespace vfix {

// Sets each value by its type (REAL/INT/BOOL as numbers, VEC3, STRING and
// the names of MODEL/CURVE as text). False with ParamSet's message ("wall.
// stiffness: 9000 N/m is outside [0, 5000] N/m") for a value the schema
// refuses, or one whose type is not the schema's (a spec compiled against
// another version of the plugin).
bool apply_param(plugin::ParamSet& set, const ParamValue& value, std::string* error);
bool apply_params(plugin::ParamSet& set, const std::vector<ParamValue>& values,
                  std::string* error);

// Parameter `index` of `set` as a spec value (origin empty: the command line).
ParamValue read_param(const plugin::ParamSet& set, uint32_t index);

}  // namespace vfix
