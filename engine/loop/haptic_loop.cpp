#include "loop/haptic_loop.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <thread>

#include "core/check.hpp"
#include "core/clock.hpp"
#include "core/rt_guard.hpp"
#include "loop/histogram.hpp"
#include "loop/realtime.hpp"
#include "loop/wait.hpp"

namespace vfix {
namespace {

// Touched before timing so that no tick takes a page fault growing the stack.
constexpr std::size_t kStackPrefaultBytes = 256 * 1024;

[[gnu::noinline]] void prefault_stack() noexcept {
  unsigned char block[kStackPrefaultBytes];
  std::memset(block, 0, sizeof block);
  // The compiler must believe the bytes are used, or it drops the stores.
  asm volatile("" : : "r"(block) : "memory");
}

// Everything the haptic thread writes, preallocated on the main thread and
// read there only after join() (which orders it).
struct Recorder {
  LatencyHistogram read, evaluate, write, compute, jitter;
  uint64_t ticks = 0;
  int64_t start_ns = 0;        // first deadline (fixed) or first tick start (free run)
  int64_t end_ns = 0;          // end of the last tick
  int64_t first_tick_ns = 0;   // start of tick 0
  int64_t last_tick_ns = 0;    // start of the last tick
  uint64_t deadline_misses = 0;
  std::atomic<uint64_t>* misses_now = nullptr;  // the loop's live copy of deadline_misses
  uint64_t skipped_deadlines = 0;
  StopReason stop_reason = StopReason::tick_limit;
  RealtimeApplied realtime;
  rt::Counts counts;
  rt::Features features;
  std::exception_ptr error;
  // The haptic thread's VFIX_DEMAND failures (core/check.hpp).
  check::Latch latch;
};

class Ticker {
 public:
  Ticker(const LoopConfig& c, const std::atomic<bool>& stop, TickHandler& h, Recorder& rec) noexcept
      : c_(c), stop_(stop), h_(h), rec_(rec) {}

  // One tick: the three phases, timed. Returns the end time. After an
  // invariant failure in a phase the rest of the tick is the handler's
  // fail_safe: no evaluate or write from state already known to be wrong,
  // and the devices commanded to their safe state at once.
  int64_t tick(const TickContext& ctx, int64_t t0) noexcept {
    last_t_ = ctx.t;
    h_.read(ctx);
    const int64_t t1 = monotonic_ns();
    if (!failed()) h_.evaluate(ctx);
    const int64_t t2 = monotonic_ns();
    if (!failed()) h_.write(ctx);
    if (failed()) h_.fail_safe(ctx);
    const int64_t t3 = monotonic_ns();
    if (c_.heartbeat_ns != nullptr) c_.heartbeat_ns->store(t3, std::memory_order_release);
    rec_.read.record(t1 - t0);
    rec_.evaluate.record(t2 - t1);
    rec_.write.record(t3 - t2);
    rec_.compute.record(t3 - t0);
    if (rec_.ticks == 0) rec_.first_tick_ns = t0;
    rec_.last_tick_ns = t0;
    rec_.end_ns = t3;
    ++rec_.ticks;
    return t3;
  }

  bool failed() const noexcept { return rec_.latch.tripped(); }
  // fail_safe ran (an invariant): it was the last command.
  bool ended_safe() const noexcept { return failed(); }
  double last_t() const noexcept { return last_t_; }

  bool stop_before_tick() noexcept {
    if (failed()) {
      rec_.stop_reason = StopReason::invariant;
      return true;
    }
    if (stop_.load(std::memory_order_relaxed)) {
      rec_.stop_reason = StopReason::requested;
      return true;
    }
    if (c_.max_ticks != 0 && rec_.ticks >= c_.max_ticks) {
      rec_.stop_reason = StopReason::tick_limit;
      return true;
    }
    return false;
  }

  void run_fixed() noexcept {
    const double ns_per_slot = 1e9 / c_.rate_hz;
    const double period_s = 1.0 / c_.rate_hz;
    const auto spin_ns = static_cast<int64_t>(std::llround(c_.spin_s * 1e9));
    // Slots whose scheduled time is before `seconds`; the tolerance keeps
    // 0.05 s at 1 kHz at 50 slots despite rounding.
    const uint64_t slot_limit =
        c_.seconds > 0 ? static_cast<uint64_t>(std::ceil(c_.seconds * c_.rate_hz - 1e-6)) : UINT64_MAX;
    // One period of lead, so that tick 0 is a real, on-time wake-up.
    const int64_t start = monotonic_ns() + static_cast<int64_t>(std::llround(ns_per_slot));
    auto deadline_of = [&](uint64_t slot) {
      return start + static_cast<int64_t>(std::llround(static_cast<double>(slot) * ns_per_slot));
    };
    rec_.start_ns = start;
    rec_.end_ns = start;
    uint64_t slot = 0;
    for (;;) {
      if (stop_before_tick()) return;
      if (slot >= slot_limit) {
        rec_.stop_reason = StopReason::duration;
        return;
      }
      const int64_t deadline = deadline_of(slot);
      wait_until(deadline, spin_ns);
      const int64_t t0 = monotonic_ns();
      rec_.jitter.record(t0 - deadline);
      const TickContext ctx{rec_.ticks, static_cast<double>(slot) * period_s, period_s};
      const int64_t end = tick(ctx, t0);
      if (end > deadline_of(slot + 1)) {
        ++rec_.deadline_misses;
        // One writer: a plain store, no read-modify-write.
        if (rec_.misses_now != nullptr)
          rec_.misses_now->store(rec_.deadline_misses, std::memory_order_relaxed);
        // First grid deadline strictly after `end`.
        uint64_t next = static_cast<uint64_t>(static_cast<double>(end - start) / ns_per_slot) + 1;
        while (deadline_of(next) <= end) ++next;
        while (next > slot + 2 && deadline_of(next - 1) > end) --next;
        // Count only deadlines inside the run: none after a final tick, none
        // past the duration's last slot.
        const bool final_tick = c_.max_ticks != 0 && rec_.ticks >= c_.max_ticks;
        if (!final_tick) rec_.skipped_deadlines += std::min(next, slot_limit) - slot - 1;
        slot = next;
      } else {
        ++slot;
      }
    }
  }

  void run_simulated() noexcept {
    const double period_s = 1.0 / c_.rate_hz;
    const uint64_t slot_limit =
        c_.seconds > 0 ? static_cast<uint64_t>(std::ceil(c_.seconds * c_.rate_hz - 1e-6)) : UINT64_MAX;
    const int64_t start = monotonic_ns();
    rec_.start_ns = start;
    rec_.end_ns = start;
    for (uint64_t slot = 0;; ++slot) {
      if (stop_before_tick()) return;
      if (slot >= slot_limit) {
        rec_.stop_reason = StopReason::duration;
        return;
      }
      tick(TickContext{rec_.ticks, static_cast<double>(slot) * period_s, period_s}, monotonic_ns());
    }
  }

  void run_free() noexcept {
    const auto limit_ns = static_cast<int64_t>(std::llround(c_.seconds * 1e9));
    const int64_t start = monotonic_ns();
    rec_.start_ns = start;
    rec_.end_ns = start;
    int64_t prev = start;
    for (;;) {
      if (stop_before_tick()) return;
      // Tick 0 starts the clock, so its t is exactly 0.
      const int64_t t0 = rec_.ticks == 0 ? start : monotonic_ns();
      if (limit_ns > 0 && t0 - start >= limit_ns) {
        rec_.stop_reason = StopReason::duration;
        return;
      }
      const double dt = rec_.ticks == 0 ? 1.0 / c_.rate_hz : static_cast<double>(t0 - prev) * 1e-9;
      prev = t0;
      tick(TickContext{rec_.ticks, static_cast<double>(t0 - start) * 1e-9, dt}, t0);
    }
  }

 private:
  const LoopConfig& c_;
  const std::atomic<bool>& stop_;
  TickHandler& h_;
  Recorder& rec_;
  double last_t_ = 0.0;
};

void haptic_thread(const LoopConfig& c, const std::atomic<bool>& stop, TickHandler& handler,
                   Recorder& rec) {
  // From here on a failed VFIX_DEMAND on this thread trips rec.latch
  // instead of aborting the process (core/check.hpp).
  check::set_thread_latch(&rec.latch);
  struct Unmark {
    ~Unmark() { check::set_thread_latch(nullptr); }
  } unmark;
  try {
    rec.realtime = apply_realtime(c.rt);
    prefault_stack();
    handler.on_start();
  } catch (...) {
    rec.error = std::current_exception();
    if (rec.realtime.memory_locked) munlockall();
    return;
  }
  if (rec.latch.tripped()) {
    // In on_start: no tick runs; the devices are sent to safety once.
    handler.fail_safe(TickContext{0, 0.0, 1.0 / c.rate_hz});
    rec.stop_reason = StopReason::invariant;
    if (rec.realtime.memory_locked) munlockall();
    return;
  }
  // Counting starts here: from now on the thread must not allocate, lock or
  // throw, and the report says whether it did.
  rt::reset();
  rt::arm();
  Ticker ticker(c, stop, handler, rec);
  if (c.free_run) ticker.run_free();
  else if (c.sim_time) ticker.run_simulated();
  else ticker.run_fixed();
  // The final command, on this thread and at once (TickHandler::on_stop);
  // then the heartbeat says "not ticking": the devices are safe, and the
  // main thread's teardown is no silence for the guardian to act on.
  if (!ticker.ended_safe()) {
    const double period = 1.0 / c.rate_hz;
    handler.on_stop(TickContext{rec.ticks, rec.ticks > 0 ? ticker.last_t() + period : 0.0, period});
  }
  if (c.heartbeat_ns != nullptr) c.heartbeat_ns->store(0, std::memory_order_release);
  rt::disarm();
  rec.counts = rt::counts();
  rec.features = rt::features();
  if (rec.realtime.memory_locked) munlockall();
}

LoopReport make_report(const LoopConfig& c, const Recorder& rec) {
  LoopReport r;
  r.ticks = rec.ticks;
  r.free_run = c.free_run;
  r.target_rate_hz = c.free_run ? 0.0 : c.rate_hz;
  r.elapsed_s = rec.ticks ? static_cast<double>(rec.end_ns - rec.start_ns) * 1e-9 : 0.0;
  const int64_t span = rec.last_tick_ns - rec.first_tick_ns;
  r.achieved_rate_hz =
      rec.ticks >= 2 && span > 0 ? static_cast<double>(rec.ticks - 1) / (static_cast<double>(span) * 1e-9) : 0.0;
  r.stop_reason = rec.stop_reason;
  r.read = rec.read.stats();
  r.evaluate = rec.evaluate.stats();
  r.write = rec.write.stats();
  r.compute = rec.compute.stats();
  r.jitter = rec.jitter.stats();
  r.deadline_misses = rec.deadline_misses;
  r.skipped_deadlines = rec.skipped_deadlines;
  r.compute_histogram = rec.compute.nonempty_buckets();
  r.realtime_notes = rec.realtime.notes;
  r.rt_guard.available = rec.features.allocations;
  r.rt_guard.locks_counted = rec.features.locks;
  r.rt_guard.throws_counted = rec.features.throws;
  r.rt_guard.allocations = rec.counts.allocations;
  r.rt_guard.frees = rec.counts.frees;
  r.rt_guard.locks = rec.counts.locks;
  r.rt_guard.throws = rec.counts.throws;
  r.invariant_failure = rec.latch.text();
  r.invariant_failures = rec.latch.failures();
  return r;
}

}  // namespace

HapticLoop::HapticLoop(LoopConfig config) : config_(config) { validate(config_); }

LoopReport HapticLoop::run(TickHandler& handler) {
  if (running_.exchange(true)) throw std::logic_error("HapticLoop::run: this loop is already running");
  struct Running {
    std::atomic<bool>& flag;
    ~Running() { flag.store(false); }
  } running{running_};

  // Allocated (and zero-filled, so faulted in) here, before the thread exists.
  auto rec = std::make_unique<Recorder>();
  misses_now_.store(0, std::memory_order_relaxed);
  rec->misses_now = &misses_now_;
  std::thread haptic([&] { haptic_thread(config_, stop_, handler, *rec); });
  haptic.join();
  if (rec->error) std::rethrow_exception(rec->error);
  return make_report(config_, *rec);
}

}  // namespace vfix
