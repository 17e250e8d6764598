#include "scene/scene_spec.hpp"

namespace vfix {

std::string SpecOrigin::text() const {
  if (file.empty()) return {};
  std::string out = file;
  if (line > 0) {
    out += ':' + std::to_string(line);
    if (column > 0) out += ':' + std::to_string(column);
  }
  return out;
}

std::vector<std::string> use_simulated_devices(SceneSpec& spec) {
  std::vector<std::string> done;
  auto swap_in = [&](std::optional<DeviceSpec>& device, std::optional<DeviceSpec>& stand_in) {
    if (!stand_in) return;
    done.push_back(stand_in->role + ": " + (device ? device->plugin.plugin : std::string("none")) +
                   " -> " + stand_in->plugin.plugin);
    device = std::move(stand_in);
    stand_in.reset();
  };
  swap_in(spec.master, spec.master_sim);
  swap_in(spec.slave, spec.slave_sim);
  return done;
}

}  // namespace vfix
