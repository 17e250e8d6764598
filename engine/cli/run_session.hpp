// `vfix run`'s session: a SceneSpec (from a script or the flags) built once,
// run by the haptic loop with the behaviour-selection thread evaluating its
// rules, and, with --watch, replaced by a new generation each time the
// script changes on disk.
//
// Threads:
//   main      builds, starts the loop and the rules, drains the plugins'
//             logs, samples the active mode, polls the script (--watch),
//             recompiles and builds a new generation, destroys an old one
//             once the haptic thread has acknowledged the swap; then
//             stops everything and prints the report.
//   runner    calls HapticLoop::run (which owns the haptic thread).
//   haptic    SceneSwitch -> the current generation's TeleopScene.
//   behaviour selection  the current generation's RuleRunner, every 10 ms;
//             stopped around a swap (the runner reads its generation's
//             ModeSet and models) and restarted with the new one's.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <optional>
#include <vector>

#include "loop/config.hpp"
#include "plugin/registry.hpp"
#include "scene/scene_spec.hpp"
#include "scene/trial_monitor.hpp"

namespace vfix::cli {

// What a study's trial monitor decided (scene/trial_monitor.hpp), filled at
// the end of run_session.
struct TrialOutcome {
  bool ran = false;      // the monitor ran (the scene was built and looped)
  bool started = false;
  TrialEnd end = TrialEnd::kNone;
  double t_start = 0;    // s, loop time (the bag's clock)
  double t_end = 0;
  uint32_t laps = 0;
  uint64_t misses = 0;   // ticks the truth could not place the tool on
};

// A study's trial (cmd_study.cpp): the monitor that judges it on the haptic
// thread, around the session's scene switch.
struct SessionTrial {
  std::string truth;     // the scene's curve model laps are judged on
  TrialRule rule;
  TrialOutcome* out = nullptr;                      // must outlive run_session
  const std::atomic<uint32_t>* keys = nullptr;      // Enter presses (main thread), or null
};

struct SessionOptions {
  LoopConfig loop;                 // rate_hz is the spec's
  std::filesystem::path script;    // empty: the spec came from the command line
  bool watch = false;              // reload the script when its files change
  bool json = false;               // the report as JSON
  // When the script's compile began: files written since are reloaded.
  std::optional<std::filesystem::file_time_type> compiled_at;
  // The compiler's warnings, printed without their summary line: the
  // session prints it once the scene is built, or with a build error.
  uint32_t compile_warnings = 0;
  // The plugin directories already scanned into the registry, so that a
  // reloaded script's new `plugins` statements are scanned once.
  std::vector<std::filesystem::path> scanned_dirs;
  // --simulate: every compile of the script (the first and each reload)
  // runs its `simulate` stand-ins in place of its devices.
  bool simulate = false;
  // Non-empty: at the end of the run, every model an update(...) changed is
  // written here, surfaces as NAME.ply and curves as NAME.csv (mm).
  std::filesystem::path save_models;
  // Non-empty: the exploration data set (every tick of the slave, with the
  // estimated contact point and normal) is recorded to this rosbag.
  std::filesystem::path record;
  // Non-empty: every tick of the session is recorded to this rosbag with a
  // study trial's topics (docs/study.md, "A trial's bag"): master and slave
  // poses and forces, the slave's setpoint, each fixture's own force, the
  // mode on change, the trial events. Crash-safe (flushed every 50 ms). Its
  // fixture and mode topics are fixed by the first scene: a reload (--watch)
  // whose fixtures or modes differ is refused.
  std::filesystem::path record_trial;
  // The guardian (docs/devices.md): "" starts vfix-guardian (next to the
  // vfix executable) when a device first asks for a slot; a path uses the
  // lab's service listening there; "off" runs without one (the devices
  // then say that nothing covers vfix's dying).
  std::string guardian;
  // A study's trial: judged, and ended, by a TrialMonitor.
  std::optional<SessionTrial> trial;
  // --view [HOST:PORT]: serve the live view (docs/view.md); "" is the
  // default address. --view-rate, --view-allow-changes.
  std::optional<std::string> view;
  double view_rate_hz = 30;
  bool view_allow_changes = false;
  bool view_wait = false;  // --view-wait: the loop starts once a page has connected
  // A status line on stderr a few times a second (a TTY, without --json).
  bool status_line = false;
  // --allow-rt-violations: a plugin that allocated, locked or threw on the
  // haptic thread is warned about, and the exit status stays as it was.
  bool allow_rt_violations = false;
};

// [main] Runs `spec` to its end (the loop's duration, a `stop` rule, SIGINT
// or SIGTERM) and prints the report on stdout; the exit code: 0 after a
// run, 1 when the scene could not be built or run, 2 for a command-line
// scene the plugins refuse (a usage error, as before scripts existed),
// kExitRtViolation (4, cli/rt_report.hpp) after a run in which a plugin
// allocated, locked or threw on the haptic thread (one line per plugin on
// stderr), unless allow_rt_violations.
int run_session(plugin::Registry& registry, SceneSpec spec, SessionOptions options);

// Whether a rule of `spec` updates a model (the session then gathers the
// exploration data set and runs the registration pipeline).
bool has_update(const SceneSpec& spec);

}  // namespace vfix::cli
