// What `vfix check` builds of a script beyond compiling it, and how check
// and run show a scene that refuses to build.
//
// check's "ok" is a promise that the script starts: after the compiler, it
// prepares the scene exactly as `vfix run` does (prepare_scene: the models
// loaded, every device, fixture and behaviour instance created, the
// composition, modes and rules resolved) and destroys it; only opening the
// devices (configure: links, peers, the guardian) is left to run.
//
// [main] Everything here allocates and reads files.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "dsl/compile.hpp"
#include "plugin/registry.hpp"
#include "scene/build_common.hpp"
#include "scene/scene_build.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::cli {

// The scene `vfix check` prepares from a compiled script: prepare_scene
// with no telemetry and no guardian, and the script's `simulate` stand-ins
// (what `vfix run --simulate` runs) created too, unconfigured, on its
// models, then dropped. nullopt and the error of the first refusal. The
// scene is the caller's to inspect (probe its fixtures, say) and destroy.
std::optional<PreparedScene> prepare_for_check(const SceneSpec& spec,
                                               const plugin::Registry& registry,
                                               BuildError* error);

// A build error about a place of a script as a DSL diagnostic (source line
// and caret); nullopt for one without a place (the command line's flags).
std::optional<dsl::Diagnostic> build_diagnostic(const BuildError& error);

// The text check and run print for a build error: the diagnostic and
// "1 error" for a script's place, else "vfix COMMAND: message". Ends with
// a newline.
std::string render_build_error(const BuildError& error, std::string_view command);

}  // namespace vfix::cli
