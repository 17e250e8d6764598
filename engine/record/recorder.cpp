#include "record/recorder.hpp"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <system_error>

#include "core/clock.hpp"

namespace vfix::record {

std::unique_ptr<Recorder> Recorder::start(const std::filesystem::path& path,
                                          const RecorderOptions& options, std::string* error) {
  if (!(options.flush_period > 0) || options.flush_period > kMaxFlushPeriod) {
    *error = "recorder: flush_period " + std::to_string(options.flush_period) +
             " s is out of range (expected 0 < period <= " + std::to_string(kMaxFlushPeriod) + " s)";
    return nullptr;
  }
  if (options.ring_capacity == 0) {
    *error = "recorder: ring_capacity must be at least 1 sample";
    return nullptr;
  }
  std::unique_ptr<Recorder> r(new Recorder(path, options));
  if (!r->writer_.open(path, error)) return nullptr;
  try {
    r->thread_ = std::thread([p = r.get()] { p->run(); });
  } catch (const std::system_error& e) {
    *error = path.string() + ": cannot start the recorder thread: " + e.what();
    return nullptr;
  }
  return r;
}

Recorder::Recorder(const std::filesystem::path& path, const RecorderOptions& options)
    : path_(path), options_(options), ring_(options.ring_capacity) {}

Recorder::~Recorder() { stop(nullptr); }

void Recorder::fail(std::string message) noexcept {
  error_ = std::move(message);
  state_.store(RecorderState::failed, std::memory_order_release);
}

void Recorder::drain() {
  ExplorationSample s;
  const bool failed = state_.load(std::memory_order_relaxed) == RecorderState::failed;
  while (ring_.try_pop(s)) {
    if (failed) {
      lost_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    std::string why;
    if (!writer_.add(s, &why)) rejected_.fetch_add(1, std::memory_order_relaxed);
  }
}

void Recorder::run() noexcept {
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

void Recorder::loop() {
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

bool Recorder::stop(std::string* error) {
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

RecorderStatus Recorder::status() const {
  RecorderStatus s;
  s.state = state_.load(std::memory_order_acquire);
  s.pushed = pushed_.load(std::memory_order_relaxed);
  s.dropped = dropped_.load(std::memory_order_relaxed);
  s.written = written_.load(std::memory_order_relaxed);
  s.rejected = rejected_.load(std::memory_order_relaxed);
  s.lost = lost_.load(std::memory_order_relaxed);
  s.flushes = flushes_.load(std::memory_order_relaxed);
  if (s.state == RecorderState::failed) s.error = error_;
  return s;
}

}  // namespace vfix::record
