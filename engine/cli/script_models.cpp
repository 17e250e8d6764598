#include "cli/script_models.hpp"

#include "cli/plugin_env.hpp"
#include "dsl/compile.hpp"
#include "record/trial_recorder.hpp"

namespace vfix::cli {

namespace fs = std::filesystem;

bool load_script_models(const fs::path& script, const std::vector<std::string>& plugin_dirs,
                        ScriptModels& out, std::string* why) {
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) {
    *why = script.string() + ": cannot read the script (" +
           (fs::exists(script, ec) ? "not a regular file" : "no such file") + ")";
    return false;
  }
  Registry registry;
  load_plugins(registry, plugin_dirs, dsl::needed_plugin_dirs(script));
  const dsl::CompileResult compiled = dsl::compile_file(script, registry);
  if (!compiled.ok()) {
    *why = script.string() + ": the script does not compile:\n" + compiled.render();
    return false;
  }
  BuildError error;
  out.scene = load_models(*compiled.spec, &error);
  if (!out.scene) {
    *why = error.message;
    return false;
  }
  out.spec = compiled.spec;
  out.script = script.string();
  return true;
}

void default_distance_targets(const SceneSpec& spec, std::string* surface, std::string* curve) {
  surface->clear();
  curve->clear();
  for (const CurveSpec& c : spec.curves)
    if (c.plan.spacing <= 0) {
      *curve = c.name;
      *surface = c.source.on_surface;
      break;
    }
  if (surface->empty() && !spec.surfaces.empty()) *surface = spec.surfaces.front().name;
}

std::string no_master_side(const fs::path& bag_path, const record::TrialBag& bag,
                           const std::string& what) {
  if (!bag.t.empty()) return {};
  return bag_path.string() + ": no " + std::string(record::kTrialMasterPose) +
         " messages: the bag has no master side to " + what + " (" +
         (bag.other_messages > 0
              ? std::to_string(bag.other_messages) +
                    " messages on other topics: an exploration bag recorded before "
                    "--record recorded the master side?"
              : std::string("it holds no messages")) +
         "; record with `vfix run ... --record BAG`)";
}

}  // namespace vfix::cli
