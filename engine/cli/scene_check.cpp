#include "cli/scene_check.hpp"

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

std::optional<dsl::Diagnostic> build_diagnostic(const BuildError& error) {
  if (error.origin.file.empty()) return std::nullopt;
  return dsl::diagnostic_at(error.origin, dsl::Severity::kError, error.what);
}

std::string render_build_error(const BuildError& error, std::string_view command) {
  if (const std::optional<dsl::Diagnostic> d = build_diagnostic(error))
    return d->render() + "1 error\n";
  return "vfix " + std::string(command) + ": " + error.message + "\n";
}

}  // namespace vfix::cli
