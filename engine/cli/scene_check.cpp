#include "cli/scene_check.hpp"

#include <cstdio>
#include <system_error>

#include "cli/plugin_env.hpp"
#include "scene/priority_check.hpp"

namespace vfix::cli {

std::optional<PreparedScene> prepare_for_check(const SceneSpec& spec,
                                               const plugin::Registry& registry,
                                               BuildError* error) {
  std::optional<PreparedScene> prepared = prepare_scene(spec, registry, nullptr, error);
  if (!prepared) return std::nullopt;
  if (spec.master_sim || spec.slave_sim) {
    SceneSpec simulated = spec;
    use_simulated_devices(simulated);
    if (!SceneDevices::create(simulated, registry, prepared->devices->models(), error))
      return std::nullopt;
  }
  return prepared;
}

namespace fs = std::filesystem;

void warn_starving_priorities(const SceneSpec& spec, SceneGeneration& generation,
                              std::vector<dsl::Diagnostic>& diagnostics) {
  for (const render::PriorityProbeFinding& f :
       probe_scene_priorities(generation.composition(), generation.models(), generation.max_elements())) {
    SpecOrigin origin;
    for (uint32_t i = 0; i < spec.nodes.size(); ++i)
      if (generation.node(i) == f.priority) {
        origin = spec.nodes[i].origin;
        break;
      }
    dsl::Diagnostic d = dsl::diagnostic_at(origin, dsl::Severity::kWarning, f.message);
    if (d.file.empty()) d.file = "check";
    std::fprintf(stderr, "%s", d.render().c_str());
    diagnostics.push_back(std::move(d));
  }
}

void report_build_error(const BuildError& error, std::vector<dsl::Diagnostic>& diagnostics) {
  // Without its "1 error": check ends with one summary of everything.
  const std::optional<dsl::Diagnostic> at = build_diagnostic(error);
  std::fprintf(stderr, "%s", at ? at->render().c_str() : ("vfix check: " + error.message + "\n").c_str());
  dsl::Diagnostic d = at.value_or(dsl::Diagnostic{});
  if (d.summary.empty()) d.summary = error.message;
  diagnostics.push_back(std::move(d));
}

uint32_t check_study_inputs(const StudySpec& study, const SceneSpec& scene,
                            plugin::Registry& registry, std::vector<fs::path>& scanned,
                            std::vector<dsl::Diagnostic>& diagnostics) {
  uint32_t errors = 0;
  if (!study.explore.empty()) {
    const std::size_t refusals = registry.refusals().size();
    scan_new_dirs(registry, scanned, dsl::needed_plugin_dirs(study.explore));
    print_refusals(registry, refusals);
    const dsl::CompileResult explore = dsl::compile_file(study.explore, registry);
    for (const dsl::Diagnostic& d : explore.diagnostics) std::fprintf(stderr, "%s", d.render().c_str());
    diagnostics.insert(diagnostics.end(), explore.diagnostics.begin(), explore.diagnostics.end());
    errors += explore.error_count;
    BuildError error;
    if (explore.ok() && !prepare_for_check(*explore.spec, registry, &error)) {
      report_build_error(error, diagnostics);
      ++errors;
    }
  }
  bool explored = false;
  for (const ConditionSpec& c : study.conditions) explored = explored || c.explored;
  if (!study.models_from.empty() && explored) {
    SceneSpec trial = scene;
    BuildError error;
    if (use_explored(trial, study.models_from).empty()) {
      // As `vfix study trial` refuses it, at the study statement.
      build_failed(&error, BuildError::Kind::kResource, study.origin,
                   "models_from: " + study.models_from.string() +
                       " holds none of the scene's models (NAME.ply for a surface, NAME.csv "
                       "for a curve, as --save-models writes them)");
      report_build_error(error, diagnostics);
      ++errors;
    } else if (!prepare_for_check(trial, registry, &error)) {
      report_build_error(error, diagnostics);
      ++errors;
    }
  }
  return errors;
}

std::vector<std::string> use_explored(SceneSpec& scene, const fs::path& dir) {
  std::vector<std::string> used;
  std::error_code ec;
  for (SurfaceSpec& s : scene.surfaces) {
    const fs::path p = dir / (s.name + ".ply");
    if (!fs::exists(p, ec)) continue;
    s.source.path = fs::absolute(p, ec);
    s.source.metres_per_unit = 1e-3;
    s.source.units_name = "mm";
    used.push_back(s.name + ".ply");
  }
  for (CurveSpec& c : scene.curves) {
    const fs::path p = dir / (c.name + ".csv");
    if (!fs::exists(p, ec)) continue;
    c.source.path = fs::absolute(p, ec);
    c.source.metres_per_unit = 1e-3;
    used.push_back(c.name + ".csv");
  }
  return used;
}

std::optional<dsl::Diagnostic> build_diagnostic(const BuildError& error) {
  if (error.origin.file.empty()) return std::nullopt;
  return dsl::diagnostic_at(error.origin, dsl::Severity::kError, error.what);
}

std::string render_build_error(const BuildError& error, std::string_view command,
                               uint32_t warnings) {
  if (const std::optional<dsl::Diagnostic> d = build_diagnostic(error))
    return d->render() + dsl::summary_line(1, warnings);
  return "vfix " + std::string(command) + ": " + error.message + "\n" +
         (warnings > 0 ? dsl::summary_line(1, warnings) : std::string());
}

}  // namespace vfix::cli
