// The exploration data set of a run, gathered while the loop runs: the
// haptic thread pushes each tick's slave reading into a lock-free ring
// (tap_push, wait-free, never blocks: a full ring drops the reading and
// counts it), and the log's own thread drains the ring every few
// milliseconds, runs the contact estimator over each mode's stream and
// keeps the samples per mode, for an update(...) rule to register from and
// for the recorder to write.
//
// Threads: construction, start(), stop() [main]; tap_push [haptic, one
// producer]; samples()/count()/drops() [any]; the sink is called on the
// log's thread.
#pragma once

#include "core/spsc_ring.hpp"
#include "explore/contact_estimator.hpp"
#include "explore/exploration_sample.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace vfix::explore {

class ExplorationLog {
 public:
  // ring_capacity: readings the haptic thread may run ahead of the drain
  // (16384 is 16 s at 1 kHz: a modeler busy registering cannot fill it).
  explicit ExplorationLog(const ContactEstimatorConfig& config = {},
                          std::size_t ring_capacity = 16384);
  ~ExplorationLog();  // stops
  ExplorationLog(const ExplorationLog&) = delete;
  ExplorationLog& operator=(const ExplorationLog&) = delete;

  // [main, before start] Called with every estimated sample, on the log's
  // thread (the recorder's push).
  void set_sink(std::function<void(const ExplorationSample&)> sink);
  // [main, before start] A second sink, called after the first (the live
  // view's contacts beside --record's bag).
  void set_view_sink(std::function<void(const ExplorationSample&)> sink);
  // [main] Keep the samples of `mode` for samples(): an
  // hour at 1 kHz is 600 MB, so only the modes an update(...) registers
  // from are kept (every mode's go to the sink). None named: all are kept.
  void keep_mode(uint32_t mode);

  void start();  // [main] idempotent
  void stop();   // [main] drains what is left, joins; idempotent

  // [haptic] Never waits; false (and counted) when the ring is full.
  bool tap_push(const TapSample& s) noexcept {
    if (ring_.try_push(s)) return true;
    drops_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  // [any] What was gathered while `mode` was active, up to the last drain;
  // flush() first to include everything pushed so far.
  std::vector<ExplorationSample> samples(uint32_t mode) const;
  std::size_t count(uint32_t mode) const;
  std::size_t contacts(uint32_t mode) const;
  uint64_t drops() const noexcept { return drops_.load(std::memory_order_relaxed); }
  uint64_t drained() const;  // readings taken off the ring so far
  // [any but the haptic thread] Waits until the ring was drained past
  // everything pushed before the call (at most ~one drain period).
  void flush();

  const ContactEstimatorConfig& config() const noexcept { return config_; }

 private:
  struct Stream {
    ContactEstimator estimator;
    std::vector<ExplorationSample> samples;
    std::size_t contacts = 0;
  };
  void run();
  std::size_t drain();

  ContactEstimatorConfig config_;
  SpscRing<TapSample> ring_;
  std::atomic<uint64_t> drops_{0};
  std::function<void(const ExplorationSample&)> sink_;
  std::function<void(const ExplorationSample&)> view_sink_;

  mutable std::mutex mutex_;  // streams_, drained_, rounds_, stop_
  std::condition_variable cv_;
  std::map<uint32_t, Stream> streams_;
  std::vector<uint32_t> kept_;  // empty: all
  // The drain thread's: the mode of the stream being drained; none before
  // the first reading. Not a sentinel value: ~0u is a real mode, "none
  // active" (ModeSet::kNone), and a run without modes pushes only that.
  std::optional<uint32_t> last_mode_;
  uint64_t drained_ = 0;      // readings taken off the ring
  uint64_t rounds_ = 0;       // drain rounds done (flush waits on it)
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace vfix::explore
