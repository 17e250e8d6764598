// A recording's scene models, for the commands that read a session's bag
// (`vfix plot`, `vfix view BAG`): the script the bag names
// (/vfix/session/script) or one given, compiled as `vfix check` compiles
// it, its models loaded; and which surface and curve the master tool's
// distances are measured to. [main]; allocates.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "record/trial_bag.hpp"
#include "scene/scene_models.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::cli {

struct ScriptModels {
  std::shared_ptr<SceneModels> scene;
  std::optional<SceneSpec> spec;
  std::string script;  // the script's path as given
};

// False with `why` naming the script (unreadable, does not compile, a model
// does not load).
bool load_script_models(const std::filesystem::path& script,
                        const std::vector<std::string>& plugin_dirs, ScriptModels& out,
                        std::string* why);

// The default target curve: the script's first curve that is not a scan
// plan, and the surface it lies on, else the script's first surface; empty
// names where there is none.
void default_distance_targets(const SceneSpec& spec, std::string* surface, std::string* curve);

// Why a bag read without error cannot be plotted or replayed: it has no
// master-side ticks (an exploration bag, or an empty one); empty when it has.
std::string no_master_side(const std::filesystem::path& bag_path, const record::TrialBag& bag,
                           const std::string& what);

}  // namespace vfix::cli
