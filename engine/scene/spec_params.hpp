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
#include "plugin/registry.hpp"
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

// A value as a person would type it back: "800 N/m", "(0.01, 0.03, 0) m",
// "true", "line" (a string without quotes), the model's name.
std::string param_text(const ParamValue& value, std::string_view unit);

// One parameter of an instance as the live view shows it: the value (SI,
// the spec's or the schema's default) with the schema's unit and range.
struct ShownParam {
  ParamValue value;
  std::string unit;   // the schema's (coherent SI, as the DSL and `vfix plugins` show it)
  bool ranged = false;  // REAL, INT, VEC3: [min, max] per component
  double min = 0, max = 0;
  std::string doc;
  std::string text;   // param_text(value, unit)
  std::string range;  // "[0, 5000] N/m", or "" without a range
};

// A plugin instance of a spec: a device ("master", "slave"), a fixture (its
// script name) or a mode's behaviour (the mode's name), with every
// parameter of its plugin's schema.
struct InstanceParams {
  std::string name;
  std::string role;    // "master", "slave", "fixture", "behavior"
  std::string plugin;
  std::vector<ShownParam> params;
};

// [main] The instances of `spec`: devices, fixtures, modes, in that order.
// An instance whose plugin `registry` lacks (or whose values it refuses) is
// listed without parameters.
std::vector<InstanceParams> instance_params(const SceneSpec& spec, const plugin::Registry& registry);

// [main] `spec` with one parameter changed, as the live view's page asks
// for it: `target` is "INSTANCE.PARAMETER" (an instance of
// instance_params()), `value_text` the value as a person types it, with its
// unit ("800 N/m", "0.8 N/mm", "(0, 0, 5) mm"). Checked by the plugin's
// ParamSet exactly as a script's value and `--set` are (a bare number for a
// dimensioned parameter, a unit of another dimension, nan or inf, a value
// outside the schema's range are refused in the DSL's words), and the
// message names the instance as a build error does ("fixture on_surface:
// surface_following.stiffness: 800 needs a unit: a stiffness, e.g.
// 800 N/m"). MODEL and CURVE parameters are refused (they bind the
// script's models). A device's parameter changes the spec (the caller's
// restart_reason then refuses it). False with `error`, spec untouched.
// `what` gets "fixture on_surface: stiffness = 800 N/m (was 1000 N/m)";
// `changed` false when the value is the one the spec already has.
bool change_spec_param(SceneSpec& spec, const plugin::Registry& registry, std::string_view target,
                       std::string_view value_text, std::string* error, std::string* what,
                       bool* changed);

}  // namespace vfix
