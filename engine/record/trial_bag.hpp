// A study trial's bag read back (docs/study.md, "A trial's bag"; written by
// the TrialRecorder, trial_recorder.hpp): every tick's master and slave
// state, the force each fixture rendered, the mode changes and the trial
// monitor's events. Indexed bags and unindexed ones (a killed trial,
// recovered by scanning as read_bag does) both read; a half-written tail is
// left out. Threads: [any]; allocates.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "record/bag_reader.hpp"

namespace vfix::record {

struct TrialBag {
  using V3 = std::array<double, 3>;
  using Q = std::array<double, 4>;  // x, y, z, w
  // One entry per recorded tick, in recording order, all of the same length
  // (slave_* are empty when the trial had no slave).
  std::vector<double> t;  // s, header stamps
  std::vector<V3> master_p;
  std::vector<Q> master_q;
  std::vector<V3> master_f;  // N, commanded to the master
  std::vector<V3> slave_p;
  std::vector<Q> slave_q;
  std::vector<V3> slave_f;         // N, measured
  std::vector<V3> slave_setpoint;  // m, the slave's commanded position
  // /vfix/fixture/<label>/wrench: labels in the order of their connections,
  // fixture_f[k][i] the force of fixture_labels[k] at tick i.
  std::vector<std::string> fixture_labels;
  std::vector<std::vector<V3>> fixture_f;
  // /vfix/operator/perceived, per tick; empty when the bag has none.
  std::vector<V3> perceived;
  // /vfix/mode (on change) and /vfix/trial/event: (t in s, text).
  std::vector<std::pair<double, std::string>> modes;
  std::vector<std::pair<double, std::string>> events;
  // /vfix/session/script: the script the session ran (an absolute path), or
  // empty when the bag does not say (TrialLayout::script).
  std::string script;

  bool indexed = false;         // false: recovered by scanning (not closed)
  uint32_t chunks = 0;
  uint64_t file_bytes = 0;
  uint64_t used_bytes = 0;
  bool truncated_tail = false;  // recovered: bytes after used_bytes left out
  std::string truncation;       // what was cut short there
  uint64_t other_messages = 0;  // on topics a trial bag does not define, skipped

  std::size_t ticks() const noexcept { return t.size(); }
  // The series of fixture `label`, or null.
  const std::vector<V3>* fixture(std::string_view label) const noexcept;
  // The mode active at time t (s): the last /vfix/mode at or before t, or
  // "" before the first (or in a bag without modes).
  std::string_view mode_at(double t) const noexcept;
};

// [any] Reads a whole trial bag. A tick must carry the master's pose and
// force (else the file is refused, naming the tick's seq and byte); the
// slave's three topics come together or not at all. Refuses what read_bag
// refuses (not a regular file, malformed records, a bag cut short before its
// first whole flush), with the file, the byte offset and what was expected.
std::optional<TrialBag> read_trial_bag(const std::filesystem::path& path, BagReadError* error);
// [any] The same on bytes in memory; `name` is what errors call the file. A
// truncated tail is never refused here (the recovered prefix, maybe empty).
std::optional<TrialBag> parse_trial_bag(std::span<const uint8_t> bytes, std::string_view name,
                                        BagReadError* error);

}  // namespace vfix::record
