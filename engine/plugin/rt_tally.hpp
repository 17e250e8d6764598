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

#include "core/rt_guard.hpp"

namespace vfix::plugin {

class RtTally {
 public:
  // [the calling thread] Before the plugin call.
  static rt::Counts before() noexcept { return rt::counts(); }
  // [the calling thread] After it: what the call added to this thread's counts.
  void after(const rt::Counts& before) noexcept { counts_ += rt::counts() - before; }

  // [main-thread, once the thread that called has been joined] The sum
  // over the instance's life.
  const rt::Counts& counts() const noexcept { return counts_; }

 private:
  rt::Counts counts_;
};

}  // namespace vfix::plugin
