#include "explore/exploration_log.hpp"

#include <algorithm>
#include <chrono>

namespace vfix::explore {

namespace {
// Often enough that flush() returns quickly and the recorder's 100 ms
// promise holds with room to spare; rarely enough to cost nothing.
constexpr auto kDrainPeriod = std::chrono::milliseconds(5);
}  // namespace

ExplorationLog::ExplorationLog(const ContactEstimatorConfig& config, std::size_t ring_capacity)
    : config_(config), ring_(ring_capacity) {}

ExplorationLog::~ExplorationLog() { stop(); }

void ExplorationLog::set_sink(std::function<void(const ExplorationSample&)> sink) {
  sink_ = std::move(sink);
}

void ExplorationLog::set_view_sink(std::function<void(const ExplorationSample&)> sink) {
  view_sink_ = std::move(sink);
}

void ExplorationLog::keep_mode(uint32_t mode) {
  std::lock_guard<std::mutex> lock(mutex_);
  kept_.push_back(mode);
}

void ExplorationLog::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void ExplorationLog::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!thread_.joinable()) return;
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
  drain();  // whatever the haptic thread pushed before it stopped
}

void ExplorationLog::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    lock.unlock();
    drain();
    lock.lock();
    ++rounds_;
    cv_.notify_all();  // flush() waiters
    cv_.wait_for(lock, kDrainPeriod, [this] { return stop_; });
  }
}

std::size_t ExplorationLog::drain() {
  std::size_t n = 0;
  TapSample t;
  // The estimator runs outside the lock; only the append takes it, so a
  // reader copying samples() holds the drain up by one copy at most.
  std::vector<ExplorationSample> batch;
  std::vector<uint32_t> batch_modes;
  while (ring_.try_pop(t)) {
    ++n;
    if (last_mode_ != t.mode) {
      // A new stream: the moving average must not mix two modes' readings.
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = streams_.try_emplace(t.mode, Stream{ContactEstimator(config_), {}, 0}).first;
      it->second.estimator.reset();
      last_mode_ = t.mode;
    }
    ExplorationSample s;
    s.t = t.t;
    s.tool_W = as_vec3(t.tool_W);
    for (int i = 0; i < 9; ++i) s.R_WT[i] = t.R_WT[i];
    s.force_W = as_vec3(t.force_W);
    s.mode = t.mode;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Stream& st = streams_.at(t.mode);
      st.estimator.add(t.t, s.tool_W, s.force_W);
      const ContactEstimate& e = st.estimator.estimate();
      s.in_contact = e.in_contact && st.estimator.settled();
      s.contact_W = e.contact_W;
      s.normal_W = e.normal_W;
      if (kept_.empty() || std::find(kept_.begin(), kept_.end(), t.mode) != kept_.end()) {
        st.samples.push_back(s);
        if (s.in_contact) ++st.contacts;
      }
      ++drained_;
    }
    if (sink_) sink_(s);
    if (view_sink_) view_sink_(s);
  }
  return n;
}

void ExplorationLog::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!thread_.joinable()) {
    lock.unlock();
    drain();
    return;
  }
  // Two drain rounds after the call: the first may have started before the
  // caller's last push was visible.
  const uint64_t until = rounds_ + 2;
  cv_.wait(lock, [&] { return rounds_ >= until || stop_; });
}

std::vector<ExplorationSample> ExplorationLog::samples(uint32_t mode) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = streams_.find(mode);
  return it == streams_.end() ? std::vector<ExplorationSample>{} : it->second.samples;
}

uint64_t ExplorationLog::drained() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return drained_;
}

std::size_t ExplorationLog::count(uint32_t mode) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = streams_.find(mode);
  return it == streams_.end() ? 0 : it->second.samples.size();
}

std::size_t ExplorationLog::contacts(uint32_t mode) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = streams_.find(mode);
  return it == streams_.end() ? 0 : it->second.contacts;
}

}  // namespace vfix::explore
