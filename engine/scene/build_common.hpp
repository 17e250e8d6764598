// What the scene builder's pieces share: the error they report, where a spec
// element came from, which plugins a built scene runs, and the lookup of a
// spec's plugin in the registry with its parameters applied.
//
// [main] Everything here allocates.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <vfix/abi.h>

#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "scene/scene_spec.hpp"

namespace vfix {

// Why a build failed, for `vfix run`'s exit code: a spec that the plugins or
// the scene refuse (kInvalid: the command line's usage error), or a file or
// a device that could not be opened (kResource). The message names the
// spec's origin and the plugin: "demo.vfx:12:3: mode scan: ...".
// `origin` and `what` are the two halves of `message` when the error is
// about a place of a script (origin.file not empty), so that `vfix check`
// and `vfix run` can show it as the DSL shows its errors, with the source
// line and a caret.
struct BuildError {
  enum class Kind : uint8_t { kInvalid, kResource };
  Kind kind = Kind::kInvalid;
  std::string message;
  SpecOrigin origin{};
  std::string what{};
};

// "ORIGIN: what", or `what` alone for the command line (empty origin).
std::string at_origin(const SpecOrigin& origin, const std::string& what);

// Sets `error` (when given) and returns false.
bool build_failed(BuildError* error, BuildError::Kind kind, std::string message);
// The same about a spec element: message = at_origin(origin, what).
bool build_failed(BuildError* error, BuildError::Kind kind, const SpecOrigin& origin,
                  std::string what);

// One plugin instance of a built scene, for reports.
struct BuiltPlugin {
  std::string role;      // "master", "slave", "fixture", "behavior"
  std::string instance;  // the script's name ("on_surface", "scan"); the role for a device
  std::string plugin;    // the registry name
  std::string version;
  SpecOrigin origin;
};

// The registry's entry for `spec` with the spec's parameters applied, or
// nullopt and a kInvalid error "ORIGIN: WHO: no fixture plugin named 'x'
// (did you mean 'y'?)" / "ORIGIN: WHO: <the ParamSet's message>". `who`
// says which element it is ("mode scan", "fixture on_path", "master").
struct ResolvedPlugin {
  const plugin::PluginEntry* entry = nullptr;
  plugin::ParamSet params;
};
std::optional<ResolvedPlugin> resolve_plugin(const plugin::Registry& registry, vfix_kind kind,
                                             const PluginSpec& spec, const std::string& who,
                                             BuildError* error);

const char* kind_name(vfix_kind kind) noexcept;  // "fixture", "behavior", "device"

}  // namespace vfix
