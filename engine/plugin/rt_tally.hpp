// Which plugin broke the real-time rules: the rt guard counts per thread
// (core/rt_guard.hpp), so each instance wrapper reads its thread's counts
// before and after every call it makes into the plugin on the haptic thread
// and keeps the difference here. A run then names the plugin that
// allocated, locked or threw, not only the thread (vfix run's report and
// exit status; docs/architecture.md, "The real-time guard").
//
// The counts move only while the calling thread is armed (the haptic loop
// arms its thread; the conformance suite arms around its calls), so a call
// from an unarmed thread adds zero. Cost per call: two rt::counts() (an
// indirect call and a TLS read each), no allocation, no lock.
#pragma once

#include <atomic>
#include <cstdint>

#include "core/rt_guard.hpp"

namespace vfix::plugin {

class RtTally {
 public:
  // [the calling thread] Before the plugin call.
  static rt::Counts before() noexcept { return rt::counts(); }
  // [the calling thread] After it: what the call added to this thread's counts.
  // Each count is stored as a relaxed atomic (one writer: a plain load
  // and store, the same instructions as `+=`), so that counts_now() may
  // read it while the loop runs.
  void after(const rt::Counts& before) noexcept {
    const rt::Counts d = rt::counts() - before;
    add(counts_.allocations, d.allocations);
    add(counts_.frees, d.frees);
    add(counts_.locks, d.locks);
    add(counts_.throws, d.throws);
  }

  // [main-thread, once the thread that called has been joined] The sum
  // over the instance's life.
  const rt::Counts& counts() const noexcept { return counts_; }
  // [any thread, while the calls go on] The sum so far (each count read
  // on its own: the four may be a call apart). The live view's warnings.
  rt::Counts counts_now() const noexcept {
    return {load(counts_.allocations), load(counts_.frees), load(counts_.locks),
            load(counts_.throws)};
  }

 private:
  static void add(uint64_t& c, uint64_t d) noexcept {
    if (d == 0) return;
    std::atomic_ref<uint64_t> a(c);
    a.store(a.load(std::memory_order_relaxed) + d, std::memory_order_relaxed);
  }
  static uint64_t load(const uint64_t& c) noexcept {
    return std::atomic_ref<uint64_t>(const_cast<uint64_t&>(c)).load(std::memory_order_relaxed);
  }

  rt::Counts counts_;
};

}  // namespace vfix::plugin
