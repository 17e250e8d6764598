// The scene half of `vfix run`'s report: which plugins ran and what the
// scene measured (forces, watchdog, device errors).
#pragma once

#include <string>
#include <vector>

#include "core/json_writer.hpp"
#include "scene/mode_set.hpp"
#include "scene/teleop_scene.hpp"

namespace vfix::cli {

struct RunPlugin {
  std::string role;  // master, slave, fixture, behavior
  std::string name;
  std::string version;
};

// `modes` may be null (a run without behaviours).
std::string format_scene_text(const TeleopScene& scene, const std::vector<RunPlugin>& plugins,
                              const ModeSet* modes = nullptr);
void write_scene_json(JsonWriter& w, const TeleopScene& scene,
                      const std::vector<RunPlugin>& plugins, const ModeSet* modes = nullptr);

}  // namespace vfix::cli
