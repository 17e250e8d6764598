// The scene half of `vfix run`'s report: which plugins ran and what the
// scene measured (forces, watchdog, device errors).
#pragma once

#include <string>
#include <vector>

#include "core/json_writer.hpp"
#include "scene/teleop_scene.hpp"

namespace vfix::cli {

struct RunPlugin {
  std::string role;  // master, slave, fixture
  std::string name;
  std::string version;
};

std::string format_scene_text(const TeleopScene& scene, const std::vector<RunPlugin>& plugins);
void write_scene_json(JsonWriter& w, const TeleopScene& scene,
                      const std::vector<RunPlugin>& plugins);

}  // namespace vfix::cli
