// What a run of the haptic loop measured, and its two renderings: text for a
// terminal, JSON for tools. Times are in seconds; the text shows microseconds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "loop/histogram.hpp"

namespace vfix {

class JsonWriter;

// invariant: an engine invariant failed on the haptic thread (a VFIX_DEMAND,
// core/check.hpp); the loop zeroed the devices and stopped.
enum class StopReason { tick_limit, duration, requested, invariant };
// "tick-limit", "duration", "requested", "invariant"
const char* to_string(StopReason r) noexcept;

// What the haptic thread did between arming (after on_start) and the end of
// the run, as counted by the rt guard (core/rt_guard.hpp).
struct RtGuardReport {
  bool available = false;       // allocations were counted (interposer linked)
  bool locks_counted = false;   // false under sanitizer builds
  bool throws_counted = false;  // false under sanitizer builds
  uint64_t allocations = 0;
  uint64_t frees = 0;
  uint64_t locks = 0;
  uint64_t throws = 0;
};

struct LoopReport {
  uint64_t ticks = 0;
  double elapsed_s = 0;         // first deadline (or first tick) to the end of the last tick
  double target_rate_hz = 0;    // 0 in free run
  double achieved_rate_hz = 0;  // (ticks - 1) / (last tick start - first tick start)
  bool free_run = false;
  StopReason stop_reason = StopReason::tick_limit;

  LatencyStats read, evaluate, write;
  LatencyStats compute;  // read + evaluate + write of one tick
  LatencyStats jitter;   // tick start - its deadline; empty in free run

  // Ticks that ended after the next deadline (the last tick included).
  uint64_t deadline_misses = 0;
  // Grid deadlines inside the run that got no tick because of re-phasing:
  // with a tick limit, the last tick's slot is ticks - 1 + skipped; with a
  // duration, ticks + skipped is the number of slots in it.
  uint64_t skipped_deadlines = 0;

  // With StopReason::invariant: "invariant failed at engine/x.cpp:123: cond
  // (message)", the first failure; and how many failures the thread
  // recorded in all (later ones in the same tick count but are not kept).
  std::string invariant_failure;
  uint64_t invariant_failures = 0;

  std::vector<HistogramBucket> compute_histogram;  // non-empty buckets, ascending
  std::vector<std::string> realtime_notes;         // what was applied or refused
  RtGuardReport rt_guard;
};

// [main-thread] Human-readable, microseconds, aligned columns, with a compact
// ASCII histogram of compute time.
std::string format_report_text(const LoopReport& report);

// [main-thread] The report as one JSON object (seconds, Hz).
void write_report_json(JsonWriter& json, const LoopReport& report);

}  // namespace vfix
