// The live view's warnings (docs/view.md, "Warnings"): what a user must
// know while `vfix run --view` runs, found by the session's main thread
// from counters the engine keeps anyway, and worded as the end-of-run
// report words it. Nothing here runs on, or adds to, the haptic thread:
// the counters are read with relaxed loads (HapticLoop::misses_now,
// RtTally::counts_now, Composition's *_now readers, the devices' link
// stats).
//
// Each warning is said once per episode: a count that rises starts one,
// and it ends when the count has not risen for `quiet_s`; a priority's
// starvation (fixture_warnings) is said once per priority and child for the
// session. [main]; allocates.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cli/link_report.hpp"
#include "cli/rt_report.hpp"
#include "scene/fixture_activity.hpp"

namespace vfix::cli {

struct LiveWarningOptions {
  double quiet_s = 5;               // s of wall time without a rise that end an episode
  double priority_after_s = 1;      // s of a priority's ticks before its starvation is said
  double rate_hz = 1000;            // the loop's (turns priority_after_s into ticks)
  bool allow_rt_violations = false; // the rt lines' wording, as at the end of the run
  bool free_run = false;            // --sim-time: no deadlines, so no misses to warn of
};

// What the engine's counters say now.
struct LiveReadings {
  uint64_t misses = 0;               // deadline misses so far
  std::vector<PluginRt> rt;          // each plugin instance's rt guard counts so far
  std::vector<DeviceLink> links;     // each device link's counters so far
  FixtureActivity priorities;        // the running scene's priorities (priority_activity_now)
};

class LiveWarnings {
 public:
  explicit LiveWarnings(LiveWarningOptions options) : o_(options) {}

  // One look at wall time `now` (s, any monotonic clock): the texts of the
  // warnings that start now. `ended`: the loop has ended (a priority's
  // starvation then needs no minimum of ticks: the report says it too).
  std::vector<std::string> poll(double now, const LiveReadings& r, bool ended = false);

 private:
  struct Episode {
    uint64_t last = 0;
    double last_rise = 0;
    bool seen = false;  // a rise was seen (last_rise is valid)
  };
  // True when `value` rose and no rise came within quiet_s before it.
  bool starts(const std::string& key, uint64_t value, double now);

  LiveWarningOptions o_;
  std::map<std::string, Episode> episodes_;
  std::set<std::string> said_;  // the priorities' keys, said once
};

}  // namespace vfix::cli
