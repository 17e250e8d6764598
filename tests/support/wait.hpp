// Waiting in tests without sleeping as synchronisation: a test waits for
// the thing it needs (a predicate, a number of ticks), with a deadline
// generous enough for a loaded 2-core machine or a sanitizer, and fails
// with a message when the deadline passes instead of asserting on whatever
// happened to be there after a fixed sleep.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "loop/tick.hpp"

namespace vfix::test {

// Polls `pred` until it holds or `timeout_s` of wall time pass; its last
// value. The poll interval only bounds how late the waiter notices, never
// what it sees.
template <class Pred>
bool wait_until(Pred pred, double timeout_s, std::chrono::microseconds poll = std::chrono::microseconds(200)) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(poll);
  }
  return true;
}

// Wraps a loop's handler and counts the ticks it completed, readable from
// any thread while the loop runs: "let the loop run N ticks" becomes "wait
// until N ticks happened", whatever the scheduler does meanwhile. One
// relaxed increment per tick on the haptic thread, release-published.
class TickCounter final : public TickHandler {
 public:
  explicit TickCounter(TickHandler& inner) noexcept : inner_(inner) {}
  void on_start() override { inner_.on_start(); }
  void read(const TickContext& c) noexcept override { inner_.read(c); }
  void evaluate(const TickContext& c) noexcept override { inner_.evaluate(c); }
  void write(const TickContext& c) noexcept override {
    inner_.write(c);
    ticks_.store(ticks_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  void fail_safe(const TickContext& c) noexcept override { inner_.fail_safe(c); }
  // [any] Ticks whose write phase has run.
  uint64_t ticks() const noexcept { return ticks_.load(std::memory_order_acquire); }

 private:
  TickHandler& inner_;
  std::atomic<uint64_t> ticks_{0};
};

// Waits until `counter` has seen at least `n` ticks; false after `timeout_s`.
inline bool wait_until_ticks(const TickCounter& counter, uint64_t n, double timeout_s) {
  return wait_until([&] { return counter.ticks() >= n; }, timeout_s,
                    std::chrono::microseconds(500));
}

}  // namespace vfix::test
