// A study trial's bag (docs/study.md, "A trial's bag"; docs/recording.md):
// the trial topics, their writer on top of BagWriter, and the recorder that
// takes the scene's TrialSamples on the haptic thread (record::TrialTap) and
// writes them, flushed at least every 50 ms like the exploration bag, so a
// killed trial leaves a bag read_trial_bag() recovers.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "record/bag_writer.hpp"
#include "record/recorder.hpp"
#include "record/trial_sample.hpp"

namespace vfix::record {

// The trial bag's fixed topics, in connection-id order; the fixture topics
// follow, connection kTrialFixedTopics + k for fixture k.
inline constexpr std::string_view kTrialMasterPose = "/vfix/master/measured_cp";
inline constexpr std::string_view kTrialMasterForce = "/vfix/master/servo_cf";
inline constexpr std::string_view kTrialSlavePose = "/vfix/slave/measured_cp";
inline constexpr std::string_view kTrialSlaveForce = "/vfix/slave/measured_cf";
inline constexpr std::string_view kTrialSlaveSetpoint = "/vfix/slave/setpoint";
inline constexpr std::string_view kTrialMode = "/vfix/mode";
inline constexpr std::string_view kTrialEvent = "/vfix/trial/event";
inline constexpr std::string_view kTrialPerceived = "/vfix/operator/perceived";
inline constexpr uint32_t kTrialFixedTopics = 8;
// "/vfix/fixture/<label>/wrench".
std::string trial_fixture_topic(std::string_view label);
// The script the session ran (TrialLayout::script), once, on the first tick:
// connection kTrialFixedTopics + the fixtures' count, when there is one.
inline constexpr std::string_view kSessionScript = "/vfix/session/script";

// What the samples' indices mean: fixed when the recording starts.
struct TrialLayout {
  // Fixture k's label (a DSL name: a letter or '_', then letters, digits,
  // '_'), distinct, at most kMaxTrialFixtures.
  std::vector<std::string> fixtures;
  // Mode index -> name; a sample's mode outside it publishes nothing.
  std::vector<std::string> modes;
  // The text of an event code and argument (scene/trial_event.hpp's
  // trial_event_text, which this room cannot include); null: "event C A".
  std::string (*event_text)(uint16_t code, uint16_t arg) = nullptr;
  // The script the session ran, an absolute path (`vfix plot` loads its
  // models from it); empty: the bag has no /vfix/session/script.
  std::string script;
};

// [main] Why `layout` cannot be recorded ("" when it can).
std::string check_trial_layout(const TrialLayout& layout);

// The trial topics' messages, written into a bag whose connection table
// holds them from connection `base` on (a trial bag: 0; a session's bag,
// session_recorder.hpp: after the exploration topics).
class TrialTopics {
 public:
  // [main] Fixes the layout; "" or why it cannot be recorded.
  std::string reset(TrialLayout layout);
  // The topics in connection order.
  std::vector<BagConnection> connections() const;
  // [recorder] One tick: the master's pose and force; with a slave its pose,
  // force and setpoint; each fixture's force; the mode when it changed; the
  // event when there is one; the perceived point when it is finite; the
  // script on the first tick. All share header.seq. False, nothing added,
  // when t is not a ROS time.
  bool add(BagWriter& bag, uint32_t base, const TrialSample& sample, std::string* error);

 private:
  TrialLayout layout_;
  std::vector<uint8_t> message_;
  uint32_t last_mode_ = kNoTrialMode;
  bool mode_published_ = false;
  bool script_published_ = false;
};

class TrialBagWriter {
 public:
  // [main] Creates or truncates `path` with the trial topics of `layout`.
  bool open(const std::filesystem::path& path, TrialLayout layout, std::string* error);
  // [recorder] One tick (TrialTopics::add).
  bool add(const TrialSample& sample, std::string* error) { return topics_.add(bag_, 0, sample, error); }
  bool flush(std::string* error) { return bag_.flush(error); }
  bool close(std::string* error, bool sync = true) { return bag_.close(error, sync); }
  uint64_t samples() const noexcept { return bag_.samples(); }
  uint64_t flushed_samples() const noexcept { return bag_.flushed_samples(); }

 private:
  BagWriter bag_;
  TrialTopics topics_;
};

class TrialRecorder final : public TrialTap {
 public:
  // [main] Null, with `error`, when the layout is refused, the file cannot
  // be created or the options are out of range.
  static std::unique_ptr<TrialRecorder> start(const std::filesystem::path& path,
                                              TrialLayout layout,
                                              const RecorderOptions& options, std::string* error);
  // [haptic] Wait-free; false (counted as dropped) when the ring is full.
  bool push(const TrialSample& sample) noexcept override { return impl_->push(sample); }
  // [any]
  uint64_t dropped() const noexcept { return impl_->dropped(); }
  uint64_t waits() const noexcept { return impl_->waits(); }
  RecorderState state() const noexcept { return impl_->state(); }
  // [main] As Recorder's.
  RecorderStatus status() const { return impl_->status(); }
  bool stop(std::string* error = nullptr) { return impl_->stop(error); }
  const std::filesystem::path& path() const noexcept { return impl_->path(); }

 private:
  using Impl = BasicRecorder<TrialSample, TrialBagWriter>;
  explicit TrialRecorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfix::record
