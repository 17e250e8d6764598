// The scene half of `vfix run`'s report: which plugins ran and what the
// scene measured (forces, watchdog, device errors). [main]
#pragma once

#include <string>
#include <vector>

#include "core/json_writer.hpp"
#include "scene/fixture_activity.hpp"
#include "scene/mode_set.hpp"
#include "scene/teleop_scene.hpp"

namespace vfix::cli {

struct RunPlugin {
  std::string role;  // master, slave, fixture, behavior
  std::string name;
  std::string version;
  std::string instance;  // the script's name for it, when it has one of its own
};

// `modes` may be null (a run without behaviours).
std::string format_scene_text(const TeleopScene& scene, const std::vector<RunPlugin>& plugins,
                              const ModeSet* modes = nullptr);
void write_scene_json(JsonWriter& w, const TeleopScene& scene,
                      const std::vector<RunPlugin>& plugins, const ModeSet* modes = nullptr);

// The same from statistics gathered over several scenes (the generations
// of a reloaded script); `force_limit_N` is the master's. With `activity`
// the report gains each fixture's activity, each priority's choices and the
// warnings of fixture_warnings() (text: "  warning: ..." lines; JSON: the
// scene's "fixtures", "priorities" and "warnings").
std::string format_scene_text(const SceneStats& stats, double force_limit_N,
                              const std::vector<RunPlugin>& plugins, const ModeSet* modes,
                              const FixtureActivity* activity = nullptr);
void write_scene_json(JsonWriter& w, const SceneStats& stats, double force_limit_N,
                      const std::vector<RunPlugin>& plugins, const ModeSet* modes,
                      const FixtureActivity* activity = nullptr);

// The activity part alone (what the two above append).
std::string format_fixture_text(const FixtureActivity& activity);
void write_fixture_json(JsonWriter& w, const FixtureActivity& activity);

// Adds a generation's statistics to a session's: counts and sums add up,
// maxima and minima combine, the final positions are `next`'s.
void accumulate(SceneStats& total, const SceneStats& next);

}  // namespace vfix::cli
