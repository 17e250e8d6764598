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

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dsl/compile.hpp"
#include "plugin/registry.hpp"
#include "scene/build_common.hpp"
#include "scene/scene_build.hpp"
#include "scene/scene_spec.hpp"
#include "scene/study_spec.hpp"

namespace vfix::cli {

// The scene `vfix check` prepares from a compiled script: prepare_scene
// with no telemetry and no guardian, and the script's `simulate` stand-ins
// (what `vfix run --simulate` runs) created too, unconfigured, on its
// models, then dropped. nullopt and the error of the first refusal. The
// scene is the caller's to inspect (probe its fixtures, say) and destroy.
std::optional<PreparedScene> prepare_for_check(const SceneSpec& spec,
                                               const plugin::Registry& registry,
                                               BuildError* error);

// [main] check's look at the prepared scene's priorities (issue 21): each
// child (but the last) of a priority that returns elements at every probed
// point (scene/priority_check.hpp) starves the children after it. A warning
// at the priority's place in the script, printed to stderr and added to
// `diagnostics`; check still says ok. It evaluates the fixtures, so only on
// a scene whose loop never ran.
void warn_starving_priorities(const SceneSpec& spec, SceneGeneration& generation,
                              std::vector<dsl::Diagnostic>& diagnostics);

// [main] check's report of a build error: rendered to stderr
// (render_build_error) and added to `diagnostics` (for --json).
void report_build_error(const BuildError& error, std::vector<dsl::Diagnostic>& diagnostics);

// A study's other inputs, as `vfix study run` meets them: the exploration
// script (explore:) compiled and prepared as check does any script, and
// the models a previous run saved (models_from:) put in place of the
// scene's and prepared, as a trial of a `models: explored` condition runs
// them. Each error is printed to stderr (rendered) and added to
// `diagnostics`; returns how many. `scanned`: the plugin directories
// already in `registry` (load_plugins), which an exploration script's
// `plugins` statements add to.
uint32_t check_study_inputs(const StudySpec& study, const SceneSpec& scene,
                            plugin::Registry& registry,
                            std::vector<std::filesystem::path>& scanned,
                            std::vector<dsl::Diagnostic>& diagnostics);

// The explored models replace the scene's models of the same names: those
// of `dir` that --save-models wrote (run_session.cpp), surfaces NAME.ply
// and curves NAME.csv, in millimetres. Returns the files used.
std::vector<std::string> use_explored(SceneSpec& scene, const std::filesystem::path& dir);

// A build error about a place of a script as a DSL diagnostic (source line
// and caret); nullopt for one without a place (the command line's flags).
std::optional<dsl::Diagnostic> build_diagnostic(const BuildError& error);

// The text run prints for a build error: the diagnostic and one summary
// ("1 error", or "1 error, N warnings" with the compiler's `warnings`,
// whose own summary was held back) for a script's place, else "vfix
// COMMAND: message" (and the summary when there were warnings). Ends with
// a newline.
std::string render_build_error(const BuildError& error, std::string_view command,
                               uint32_t warnings = 0);

}  // namespace vfix::cli
