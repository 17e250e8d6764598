// How `vfix conform` was asked to run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vfix::conform {

// Strictness levels (docs/conformance.md):
//   0  loads: descriptor-valid and create-destroy only
//   1  the documented CI minimum: every check; timing only WARNs
//   2  --strict: every check, and a timing over budget FAILs
inline constexpr int kMaxLevel = 2;
inline constexpr int kCiLevel = 1;

struct Options {
  int level = kCiLevel;
  bool strict() const noexcept { return level >= 2; }
  uint64_t seed = 0;
  double budget_us = 20.0;      // timing: p99 of one evaluate
  double timeout_s = 30.0;      // per check, child process included
  std::vector<std::string> checks;  // ids to run; empty: all of the level
  // "name=value" over the defaults for the device checks (--set): the
  // address of a networked device's peer (its emulator or the hardware).
  std::vector<std::string> sets;
  double device_budget_us = 100.0;  // device-timing: p99 of one read or write
  // device-realtime's ticks of read and write at 1 kHz (real time); device-
  // timing times half as many. Fewer only where the time matters more than
  // the count (the suite's own tests under a sanitizer): every declared
  // command still gets its share, a twentieth of the ticks at a time.
  int device_ticks = kDefaultDeviceTicks;
  static constexpr int kDefaultDeviceTicks = 2000;
  static constexpr int kMinDeviceTicks = 100;
};

}  // namespace vfix::conform
