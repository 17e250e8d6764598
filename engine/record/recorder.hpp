// The recorder: the haptic thread pushes exploration samples into a
// lock-free ring and never waits; a background thread drains the ring into
// a BagWriter and flushes at least every flush_period, so that a killed
// process leaves a bag readable up to a flush at most flush_period (plus the
// recorder thread's wake-up and write time) old. See docs/recording.md.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "core/spsc_ring.hpp"
#include "record/bag_writer.hpp"
#include "record/exploration_sample.hpp"

namespace vfix::record {

struct RecorderOptions {
  // s. At most kMaxFlushPeriod: the promise is a file at most 100 ms
  // behind, and half of that is left for the thread's scheduling and write.
  double flush_period = 0.05;
  // Samples: 8 s at 1 kHz, so that a disk stall of seconds drops nothing.
  std::size_t ring_capacity = 8192;
  // fdatasync on close: a closed bag then survives power loss, not only a
  // killed process.
  bool sync_on_close = true;
};

inline constexpr double kMaxFlushPeriod = 0.05;

enum class RecorderState : uint8_t {
  recording,  // writing
  failed,     // a write failed (disk full, ...): samples are drained and lost
  closed,     // stop() wrote the index
};

struct RecorderStatus {
  RecorderState state = RecorderState::recording;
  uint64_t pushed = 0;    // accepted by push()
  uint64_t dropped = 0;   // refused by push(): the ring was full
  uint64_t written = 0;   // in the bag, flushed
  uint64_t rejected = 0;  // not recordable (t not a ROS time), skipped
  uint64_t lost = 0;      // drained after a failure, not written
  uint64_t flushes = 0;
  std::string error;      // when failed, or when stop() failed
};

class Recorder {
 public:
  // [main] Creates (truncates) `path`, writes the bag header and starts the
  // recorder thread. Null, with `error` set, when the file cannot be created
  // or the options are out of range.
  static std::unique_ptr<Recorder> start(const std::filesystem::path& path,
                                         const RecorderOptions& options, std::string* error);

  // [main] stop().
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // [haptic] Queues a copy of the sample: a few loads and stores, no
  // allocation, no lock, no system call. False (and counted as dropped) when
  // the ring is full; the sample is then not recorded. One pushing thread
  // only: the ring is single-producer.
  bool push(const ExplorationSample& sample) noexcept {
    if (ring_.try_push(sample)) {
      // One writer (this thread): load and store, no read-modify-write.
      pushed_.store(pushed_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return true;
    }
    dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;
  }

  // [any] Counts so far; cheap, no allocation.
  uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  RecorderState state() const noexcept { return state_.load(std::memory_order_acquire); }

  // [main] Counts and the error, if any (copies the message: allocates).
  RecorderStatus status() const;

  // [main] Drains what was pushed before the call, flushes, writes the index
  // and joins the thread. False, with `error`, when the recording failed or
  // closing it did; the file is then still readable up to its last flush.
  // Idempotent.
  bool stop(std::string* error = nullptr);

  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  Recorder(const std::filesystem::path& path, const RecorderOptions& options);
  void run() noexcept;         // [recorder]
  void loop();                 // [recorder]
  void drain();               // [recorder]; throws only bad_alloc
  void fail(std::string message) noexcept;  // [recorder]

  const std::filesystem::path path_;
  const RecorderOptions options_;
  SpscRing<ExplorationSample> ring_;
  BagWriter writer_;  // only the recorder thread touches it while it runs
  std::thread thread_;

  std::atomic<bool> stop_requested_{false};
  std::atomic<RecorderState> state_{RecorderState::recording};
  std::string error_;  // written once before state_ becomes failed (release)
  bool stopped_ = false;  // [main]
  bool stop_ok_ = true;   // [main]
  std::string stop_error_;  // [main]

  std::atomic<uint64_t> pushed_{0};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<uint64_t> written_{0};
  std::atomic<uint64_t> rejected_{0};
  std::atomic<uint64_t> lost_{0};
  std::atomic<uint64_t> flushes_{0};
};

}  // namespace vfix::record
