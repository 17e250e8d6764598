// The recorder: the haptic thread pushes samples (an exploration's, a
// trial's: any trivially copyable Sample a Writer can add) into a lock-free
// ring and never waits; a background thread drains the ring into
// a BagWriter and flushes at least every flush_period, so that a killed
// process leaves a bag readable up to a flush at most flush_period (plus the
// recorder thread's wake-up and write time) old. See docs/recording.md.
#pragma once

#include <pthread.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <thread>
#include <tuple>
#include <type_traits>
#include <utility>

#include "core/clock.hpp"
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
  // Simulated time only (LoopConfig::sim_time): a full ring makes push()
  // wait for the recorder thread (yielding, at most kMaxPushWait) instead of
  // dropping the sample. A simulation outruns any writer (explore.vfx: some
  // 90 kHz of simulated ticks), and there the haptic thread has no wall-clock
  // deadline to keep, while a dropped tick is a hole in the data that depends
  // on the machine's load. Never with real devices: it makes the haptic
  // thread wait.
  bool wait_when_full = false;
};

// s: the most a waiting push() waits before it drops (a stalled disk).
inline constexpr double kMaxPushWait = 5.0;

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

// Writer: open(path, open_args..., error), add(const Sample&, error) (and
// add(const M&, error) for each of More), flush(error), close(error, sync),
// flushed_samples() (BagWriter's shape).
// More: further sample types, each with a ring of its own (and so a
// producer of its own: a session's trial ticks come from the haptic thread,
// its exploration samples from the exploration log's thread), drained by
// the one recorder thread into the one writer.
template <class Sample, class Writer, class... More>
class BasicRecorder {
  static constexpr std::size_t kRings = 1 + sizeof...(More);
  template <class S>
  static constexpr std::size_t ring_of() {
    constexpr bool match[] = {std::is_same_v<S, Sample>, std::is_same_v<S, More>...};
    for (std::size_t k = 0; k < kRings; ++k)
      if (match[k]) return k;
    return kRings;
  }

 public:
  // [main] Creates (truncates) `path`, writes the bag header (the writer's
  // open(path, open_args..., error)) and starts the recorder thread. Null,
  // with `error` set, when the file cannot be created or the options are out
  // of range.
  template <class... OpenArgs>
  static std::unique_ptr<BasicRecorder> start(const std::filesystem::path& path,
                                              const RecorderOptions& options, std::string* error,
                                              OpenArgs&&... open_args);

  // [main] stop().
  ~BasicRecorder() { stop(nullptr); }
  BasicRecorder(const BasicRecorder&) = delete;
  BasicRecorder& operator=(const BasicRecorder&) = delete;

  // [haptic] Queues a copy of the sample: a few loads and stores, no
  // allocation, no lock, no system call. False (and counted as dropped) when
  // the ring is full; the sample is then not recorded. One pushing thread
  // per sample type only: each ring is single-producer.
  // With RecorderOptions::wait_when_full a full ring is waited on instead.
  template <class S>
  bool push(const S& sample) noexcept {
    constexpr std::size_t k = ring_of<S>();
    static_assert(k < kRings, "the recorder has no ring for this sample type");
    if (std::get<k>(rings_).try_push(sample) ||
        (options_.wait_when_full && push_waiting(std::get<k>(rings_), sample, waits_[k]))) {
      // One writer (this thread): load and store, no read-modify-write.
      bump(pushed_[k]);
      return true;
    }
    bump(dropped_[k]);
    return false;
  }
  // [any] Pushes that found the ring full and waited (wait_when_full): all
  // rings', or those of sample type S.
  uint64_t waits() const noexcept { return sum(waits_); }
  template <class S>
  uint64_t waits_of() const noexcept { return waits_[ring_of<S>()].load(std::memory_order_relaxed); }

  // [any] Counts so far; cheap, no allocation.
  uint64_t dropped() const noexcept { return sum(dropped_); }
  template <class S>
  uint64_t dropped_of() const noexcept { return dropped_[ring_of<S>()].load(std::memory_order_relaxed); }
  RecorderState state() const noexcept { return state_.load(std::memory_order_acquire); }

  // [main] Counts and the error, if any (copies the message: allocates);
  // the counts are all rings' together.
  RecorderStatus status() const;

  // [main, after stop()] The writer, for counts of its own (per sample type).
  const Writer& writer() const noexcept { return writer_; }

  // [main] Drains what was pushed before the call, flushes, writes the index
  // and joins the thread. False, with `error`, when the recording failed or
  // closing it did; the file is then still readable up to its last flush.
  // Idempotent.
  bool stop(std::string* error = nullptr);

  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  using Counter = std::atomic<uint64_t>;
  BasicRecorder(const std::filesystem::path& path, const RecorderOptions& options)
      : path_(path),
        options_(options),
        rings_(options.ring_capacity, capacity_for<More>(options.ring_capacity)...) {}
  template <class>
  static std::size_t capacity_for(std::size_t n) noexcept { return n; }
  static void bump(Counter& c) noexcept {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  static uint64_t sum(const std::array<Counter, kRings>& cs) noexcept {
    uint64_t n = 0;
    for (const Counter& c : cs) n += c.load(std::memory_order_relaxed);
    return n;
  }
  void run() noexcept;         // [recorder]
  void loop();                 // [recorder]
  void drain();               // [recorder]; throws only bad_alloc
  template <class S>
  void drain(SpscRing<S>& ring, bool failed);  // [recorder]
  void fail(std::string message) noexcept;  // [recorder]
  template <class S>  // [the ring's producer], sim time only
  bool push_waiting(SpscRing<S>& ring, const S& sample, Counter& waits) noexcept;

  const std::filesystem::path path_;
  const RecorderOptions options_;
  std::tuple<SpscRing<Sample>, SpscRing<More>...> rings_;
  Writer writer_;  // only the recorder thread touches it while it runs
  std::thread thread_;

  std::atomic<bool> stop_requested_{false};
  std::atomic<RecorderState> state_{RecorderState::recording};
  std::string error_;  // written once before state_ becomes failed (release)
  bool stopped_ = false;  // [main]
  bool stop_ok_ = true;   // [main]
  std::string stop_error_;  // [main]

  std::array<Counter, kRings> pushed_{};
  std::array<Counter, kRings> dropped_{};
  std::array<Counter, kRings> waits_{};
  Counter written_{0};
  Counter rejected_{0};
  Counter lost_{0};
  Counter flushes_{0};
};

template <class Sample, class Writer, class... More>
template <class... OpenArgs>
std::unique_ptr<BasicRecorder<Sample, Writer, More...>> BasicRecorder<Sample, Writer, More...>::start(
    const std::filesystem::path& path, const RecorderOptions& options, std::string* error,
    OpenArgs&&... open_args) {
  if (!(options.flush_period > 0) || options.flush_period > kMaxFlushPeriod) {
    *error = "recorder: flush_period " + std::to_string(options.flush_period) +
             " s is out of range (expected 0 < period <= " + std::to_string(kMaxFlushPeriod) + " s)";
    return nullptr;
  }
  if (options.ring_capacity == 0) {
    *error = "recorder: ring_capacity must be at least 1 sample";
    return nullptr;
  }
  std::unique_ptr<BasicRecorder> r(new BasicRecorder(path, options));
  if (!r->writer_.open(path, std::forward<OpenArgs>(open_args)..., error)) return nullptr;
  try {
    r->thread_ = std::thread([p = r.get()] { p->run(); });
  } catch (const std::system_error& e) {
    *error = path.string() + ": cannot start the recorder thread: " + e.what();
    return nullptr;
  }
  return r;
}

template <class Sample, class Writer, class... More>
template <class S>
bool BasicRecorder<Sample, Writer, More...>::push_waiting(SpscRing<S>& ring, const S& sample,
                                                          Counter& waits) noexcept {
  bump(waits);
  const int64_t give_up = monotonic_ns() + static_cast<int64_t>(kMaxPushWait * 1e9);
  // The recorder thread drains every few ms, a failed one too (its samples
  // then count as lost): the ring empties unless the thread is stuck.
  do {
    std::this_thread::yield();
    if (ring.try_push(sample)) return true;
  } while (monotonic_ns() < give_up);
  return false;
}

template <class Sample, class Writer, class... More>
void BasicRecorder<Sample, Writer, More...>::fail(std::string message) noexcept {
  error_ = std::move(message);
  state_.store(RecorderState::failed, std::memory_order_release);
}

template <class Sample, class Writer, class... More>
void BasicRecorder<Sample, Writer, More...>::drain() {
  const bool failed = state_.load(std::memory_order_relaxed) == RecorderState::failed;
  std::apply([&](auto&... ring) { (drain(ring, failed), ...); }, rings_);
}

template <class Sample, class Writer, class... More>
template <class S>
void BasicRecorder<Sample, Writer, More...>::drain(SpscRing<S>& ring, bool failed) {
  S s;
  while (ring.try_pop(s)) {
    if (failed) {
      lost_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    std::string why;
    if (!writer_.add(s, &why)) rejected_.fetch_add(1, std::memory_order_relaxed);
  }
}

template <class Sample, class Writer, class... More>
void BasicRecorder<Sample, Writer, More...>::run() noexcept {
  // The writer's buffers can only fail to grow (bad_alloc): a status like a
  // failed write, not the end of the process.
  try {
    loop();
  } catch (const std::exception& e) {
    fail(path_.string() + ": recorder thread: " + e.what());
    // Failed: drain (and count as lost) until stopped, so push never fills up.
    while (!stop_requested_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    drain();
  }
}

template <class Sample, class Writer, class... More>
void BasicRecorder<Sample, Writer, More...>::loop() {
  using namespace std::chrono;
  // Named, so that top -H and a debugger show which thread is writing.
  pthread_setname_np(pthread_self(), "vfix-recorder");
  const auto period_ns = static_cast<int64_t>(std::llround(options_.flush_period * 1e9));
  // Drained a few times per flush period: keeps the ring short and spreads
  // the encoding work; the flush itself is what bounds the data's age.
  const int64_t poll_ns = std::min<int64_t>(period_ns / 4, 10'000'000);
  int64_t next_flush = monotonic_ns() + period_ns;
  while (!stop_requested_.load(std::memory_order_acquire)) {
    drain();
    const int64_t now = monotonic_ns();
    if (now >= next_flush) {
      if (state_.load(std::memory_order_relaxed) == RecorderState::recording) {
        std::string why;
        if (writer_.flush(&why)) {
          flushes_.fetch_add(1, std::memory_order_relaxed);
          written_.store(writer_.flushed_samples(), std::memory_order_relaxed);
        } else {
          fail(std::move(why));
        }
      }
      // On the grid, so that a late wake-up does not push every later
      // flush back; after a long stall, a fresh start.
      next_flush += period_ns;
      if (next_flush <= now) next_flush = now + period_ns;
    }
    const int64_t wait = std::min(poll_ns, next_flush - monotonic_ns());
    if (wait > 0) std::this_thread::sleep_for(nanoseconds(wait));
  }
  drain();
}

template <class Sample, class Writer, class... More>
bool BasicRecorder<Sample, Writer, More...>::stop(std::string* error) {
  if (!stopped_) {
    stopped_ = true;
    stop_requested_.store(true, std::memory_order_release);
    if (thread_.joinable()) thread_.join();
    // The thread is gone: its writer, counters and error are ours now.
    if (state_.load(std::memory_order_acquire) == RecorderState::failed) {
      stop_ok_ = false;
      stop_error_ = error_;
      std::string ignored;
      writer_.close(&ignored, false);  // the descriptor only: no index after a failed write
    } else {
      stop_ok_ = writer_.close(&stop_error_, options_.sync_on_close);
      written_.store(writer_.flushed_samples(), std::memory_order_relaxed);
      if (stop_ok_) {
        state_.store(RecorderState::closed, std::memory_order_release);
      } else {
        error_ = stop_error_;
        state_.store(RecorderState::failed, std::memory_order_release);
      }
    }
  }
  if (!stop_ok_ && error) *error = stop_error_;
  return stop_ok_;
}

template <class Sample, class Writer, class... More>
RecorderStatus BasicRecorder<Sample, Writer, More...>::status() const {
  RecorderStatus s;
  s.state = state_.load(std::memory_order_acquire);
  s.pushed = sum(pushed_);
  s.dropped = sum(dropped_);
  s.written = written_.load(std::memory_order_relaxed);
  s.rejected = rejected_.load(std::memory_order_relaxed);
  s.lost = lost_.load(std::memory_order_relaxed);
  s.flushes = flushes_.load(std::memory_order_relaxed);
  if (s.state == RecorderState::failed) s.error = error_;
  return s;
}

using Recorder = BasicRecorder<ExplorationSample, BagWriter>;
extern template class BasicRecorder<ExplorationSample, BagWriter>;

}  // namespace vfix::record
