// A plugin call of a script (`surface_following(surface, stiffness: 800 N/m)`)
// checked against the plugin's parameter schema: the plugin exists and is
// of the kind the statement needs, every argument names a parameter (or is
// a model or curve bound by position), every value has the parameter's type,
// dimension and range (checked by plugin::ParamSet, so the bounds are the
// engine's), and every model the plugin would look up by default exists.
#pragma once

#include <vfix/abi.h>

#include <string>

#include "dsl/checker.hpp"

namespace vfix {
struct PluginSpec;
struct SpecOrigin;
}  // namespace vfix

namespace vfix::dsl {

// Where `at` is, for a spec element's messages at run time.
SpecOrigin origin_of(const SourceSet& sources, Span at);

// "fixture", "behaviour", "device".
std::string kind_word(vfix_kind kind);

struct PluginCall {
  vfix_kind kind = VFIX_KIND_FIXTURE;
  // Reserved argument name taken out of the call (a mode's `fixtures:`),
  // or empty.
  std::string reserved;
  const Arg* reserved_arg = nullptr;  // out: the reserved argument, if given
};

// Fills `out` from `call` (a kCall). False after reporting every error of
// the call; a plugin that is unknown stops the check of its arguments,
// except for names of models in them, which are marked used.
bool bind_plugin_call(Checker& checker, const Expr& call, PluginCall& how, PluginSpec& out);

}  // namespace vfix::dsl
