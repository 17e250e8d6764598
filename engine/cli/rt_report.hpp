// Which plugin instance broke the real-time rules on the haptic thread: the
// rt guard's per-thread counts (loop/report.hpp's RtGuardReport) split by
// the instance whose call made them (plugin/rt_tally.hpp), the rest the
// engine's. `vfix run` prints the table in its report and, for each
// offending plugin, one line on stderr; its exit status is then
// kExitRtViolation unless --allow-rt-violations. [main]
#pragma once

#include <string>
#include <vector>

#include "core/json_writer.hpp"
#include "core/rt_guard.hpp"
#include "loop/report.hpp"

namespace vfix::cli {

// vfix run's exit status when a plugin allocated, locked or threw on the
// haptic thread (0 ok, 1 failed, 2 usage).
inline constexpr int kExitRtViolation = 4;

struct PluginRt {
  std::string role;      // master, slave, fixture, behavior
  std::string instance;  // the script's name ("my_wall"); the role for a device
  std::string plugin;    // the registry name
  rt::Counts counts;
};

struct RtAttribution {
  std::vector<PluginRt> plugins;
  rt::Counts engine;  // the haptic thread's counts outside every plugin call
  bool available = false, locks_counted = false, throws_counted = false;
};

// The engine's share: the thread's totals less the plugins' (each count
// clamped at zero: a plugin call made on an armed thread other than the
// haptic one, as none is in vfix run, would otherwise go negative).
RtAttribution attribute_rt(const RtGuardReport& thread, std::vector<PluginRt> plugins);

// "rt guard by plugin (...)" and a table of role, name, plugin and the four
// counts (a count this build cannot make is "-"), the engine's last.
std::string format_rt_text(const RtAttribution& a);
// {"available", "locks_counted", "throws_counted", "plugins": [{role, name,
// plugin, allocations, frees, locks, throws}], "engine": {allocations, ...}}
void write_rt_json(JsonWriter& w, const RtAttribution& a);

// One line per plugin with any count, for stderr: "plugin 'my_fixture'
// (fixture my_wall) allocated 1000 times on the haptic thread; fix it or
// pass --allow-rt-violations" (`allowed`: "warning: plugin ...; allowed by
// --allow-rt-violations"), then a warning for the engine's, if any. No
// "vfix run: " prefix, no newline.
std::vector<std::string> rt_violation_lines(const RtAttribution& a, bool allowed);
// Any plugin with any count (the engine's own do not count: not the user's to fix).
bool plugin_violated(const RtAttribution& a);

}  // namespace vfix::cli
