// A session's bag (`vfix run --record`, docs/recording.md "A session's
// bag"): the exploration topics (the slave's pose and force, the estimated
// contact and normal) and the trial topics (the master's pose and force,
// each fixture's force, the mode, the events) in one file, so that one
// recording has both sides. Two producers, two rings, one recorder thread
// and one writer: the trial ticks come from the haptic thread (the scene's
// TrialTap), the exploration samples from the exploration log's thread
// (its sink). The same flush grid and crash safety as either bag alone;
// read_bag() reads its exploration topics, read_trial_bag() its trial
// topics, each skipping the other's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "record/bag_writer.hpp"
#include "record/exploration_sample.hpp"
#include "record/recorder.hpp"
#include "record/trial_recorder.hpp"
#include "record/trial_sample.hpp"

namespace vfix::record {

// Connections 0..3 are the exploration topics (BagWriter's table, so that
// BagWriter::add writes them), the trial topics follow from here.
inline constexpr uint32_t kSessionTrialBase = static_cast<uint32_t>(kTopicCount);

class SessionBagWriter {
 public:
  // [main] Creates or truncates `path` with both topic sets.
  bool open(const std::filesystem::path& path, TrialLayout layout, std::string* error);
  // [recorder] An exploration sample, a trial tick: each takes its own
  // header.seq from the one counter, so the messages that share a seq are
  // one sample of one kind.
  bool add(const ExplorationSample& sample, std::string* error);
  bool add(const TrialSample& sample, std::string* error);
  bool flush(std::string* error);
  bool close(std::string* error, bool sync = true);
  uint64_t samples() const noexcept { return bag_.samples(); }
  uint64_t flushed_samples() const noexcept { return bag_.flushed_samples(); }
  // In the file as of the last flush (close flushes), by kind.
  uint64_t flushed_exploration() const noexcept { return flushed_exploration_; }
  uint64_t flushed_ticks() const noexcept { return flushed_ticks_; }

 private:
  BagWriter bag_;
  TrialTopics topics_;
  uint64_t exploration_ = 0, ticks_ = 0;
  uint64_t flushed_exploration_ = 0, flushed_ticks_ = 0;
};

class SessionRecorder final : public TrialTap {
 public:
  // [main] Null, with `error`, when the layout is refused, the file cannot
  // be created or the options are out of range. wait_when_full applies to
  // both rings.
  static std::unique_ptr<SessionRecorder> start(const std::filesystem::path& path,
                                                TrialLayout layout,
                                                const RecorderOptions& options, std::string* error);
  // [haptic] A tick: wait-free; false (counted) when its ring is full.
  bool push(const TrialSample& sample) noexcept override { return impl_->push(sample); }
  // [the exploration log's thread] A sample: the same.
  bool push(const ExplorationSample& sample) noexcept { return impl_->push(sample); }
  // [any]
  uint64_t ticks_dropped() const noexcept { return impl_->dropped_of<TrialSample>(); }
  uint64_t exploration_dropped() const noexcept { return impl_->dropped_of<ExplorationSample>(); }
  uint64_t waits() const noexcept { return impl_->waits(); }
  RecorderState state() const noexcept { return impl_->state(); }
  // [main] Both kinds' counts together; stop(), as Recorder's.
  RecorderStatus status() const { return impl_->status(); }
  bool stop(std::string* error = nullptr) { return impl_->stop(error); }
  // [main, after stop()] In the file, by kind.
  uint64_t ticks_written() const noexcept { return impl_->writer().flushed_ticks(); }
  uint64_t exploration_written() const noexcept { return impl_->writer().flushed_exploration(); }
  const std::filesystem::path& path() const noexcept { return impl_->path(); }

 private:
  using Impl = BasicRecorder<TrialSample, SessionBagWriter, ExplorationSample>;
  explicit SessionRecorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfix::record
