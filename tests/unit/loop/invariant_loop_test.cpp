// A VFIX_DEMAND that fails on the haptic thread (core/check.hpp): the loop
// skips the rest of the tick, has the handler command zero force
// (fail_safe), stops after that tick and reports file:line, condition and
// message; and the haptic thread allocates, locks and throws nothing doing
// it (the rt guard, linked into this executable, counts).
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>

#include "core/check.hpp"
#include "core/snapshot.hpp"
#include "loop/haptic_loop.hpp"

namespace {

using vfix::HapticLoop;
using vfix::LoopConfig;
using vfix::LoopReport;
using vfix::StopReason;
using vfix::TickContext;

enum class Phase { none, on_start, read, evaluate, write };

// A device-like handler: evaluate computes a force, write "sends" it; the
// planted check fails at tick `fail_at` in phase `where`.
struct Planted : vfix::TickHandler {
  Phase where = Phase::none;
  uint64_t fail_at = 0;
  int line = 0;  // of the planted VFIX_DEMAND, once it ran

  uint64_t reads = 0, evaluates = 0, writes = 0, fail_safes = 0, on_stops = 0;
  uint64_t fail_safe_tick = ~0ull;
  double computed_force = 0;  // N, what evaluate decided this tick
  double sent_force = 0;      // N, the last command the "device" got
  bool demand_result = true;

  void plant(Phase here, const TickContext& c) noexcept {
    if (where != here || c.index != fail_at) return;
    line = __LINE__ + 1;
    demand_result = VFIX_DEMAND(c.index != fail_at, "tick ", c.index, " in phase ", static_cast<int>(here));
  }
  void on_start() override {
    if (where == Phase::on_start) {
      line = __LINE__ + 1;
      demand_result = VFIX_DEMAND(where != Phase::on_start, "warm-up");
    }
  }
  void read(const TickContext& c) noexcept override {
    ++reads;
    plant(Phase::read, c);
  }
  void evaluate(const TickContext& c) noexcept override {
    ++evaluates;
    computed_force = 2.5;  // pressing on the operator's hand
    plant(Phase::evaluate, c);
  }
  void write(const TickContext& c) noexcept override {
    ++writes;
    sent_force = computed_force;
    plant(Phase::write, c);
  }
  void fail_safe(const TickContext& c) noexcept override {
    ++fail_safes;
    fail_safe_tick = c.index;
    sent_force = 0;  // the master's zero-force command
  }
  void on_stop(const TickContext&) noexcept override {
    ++on_stops;
    sent_force = 0;
  }
};

LoopReport run_planted(Planted& h, uint64_t max_ticks = 1000) {
  LoopConfig c;
  c.rate_hz = 5000;
  c.max_ticks = max_ticks;
  HapticLoop loop(c);
  return loop.run(h);
}

void expect_no_violation(const LoopReport& r) {
  ASSERT_TRUE(r.rt_guard.available) << "the test links the interposer; counting must work";
  EXPECT_EQ(r.rt_guard.allocations, 0u) << "recording the failure allocated";
  EXPECT_EQ(r.rt_guard.frees, 0u);
  if (r.rt_guard.locks_counted) {
    EXPECT_EQ(r.rt_guard.locks, 0u);
  }
  if (r.rt_guard.throws_counted) {
    EXPECT_EQ(r.rt_guard.throws, 0u);
  }
}

std::string failed_at(int line) {
  return "invariant failed at tests/unit/loop/invariant_loop_test.cpp:" + std::to_string(line) + ": ";
}

TEST(HapticInvariant, AFailureInEvaluateZeroesTheForceStopsTheLoopAndSaysWhere) {
  Planted h;
  h.where = Phase::evaluate;
  h.fail_at = 40;
  const LoopReport r = run_planted(h);
  EXPECT_FALSE(h.demand_result) << "on the haptic thread the check returns false, never aborts";
  EXPECT_EQ(r.stop_reason, StopReason::invariant);
  EXPECT_EQ(r.ticks, 41u) << "the failing tick is the last";
  EXPECT_EQ(h.reads, 41u);
  EXPECT_EQ(h.evaluates, 41u);
  EXPECT_EQ(h.writes, 40u) << "the failing tick's force is never written";
  EXPECT_EQ(h.fail_safes, 1u);
  EXPECT_EQ(h.fail_safe_tick, 40u);
  EXPECT_EQ(h.sent_force, 0.0) << "the last command is zero force";
  EXPECT_EQ(r.invariant_failure, failed_at(h.line) + "c.index != fail_at (tick 40 in phase 3)");
  EXPECT_EQ(r.invariant_failures, 1u);
  expect_no_violation(r);

  const std::string text = vfix::format_report_text(r);
  EXPECT_NE(text.find("stopped by: invariant\n" + r.invariant_failure + "\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("zero force"), std::string::npos) << text;
}

TEST(HapticInvariant, AFailureInReadSkipsEvaluateAndWrite) {
  Planted h;
  h.where = Phase::read;
  h.fail_at = 7;
  const LoopReport r = run_planted(h);
  EXPECT_EQ(r.stop_reason, StopReason::invariant);
  EXPECT_EQ(r.ticks, 8u);
  EXPECT_EQ(h.evaluates, 7u);
  EXPECT_EQ(h.writes, 7u);
  EXPECT_EQ(h.fail_safe_tick, 7u);
  EXPECT_EQ(h.sent_force, 0.0);
  EXPECT_EQ(r.invariant_failure, failed_at(h.line) + "c.index != fail_at (tick 7 in phase 2)");
  expect_no_violation(r);
}

TEST(HapticInvariant, AFailureInWriteIsFollowedByTheZeroCommand) {
  Planted h;
  h.where = Phase::write;
  h.fail_at = 3;
  const LoopReport r = run_planted(h);
  EXPECT_EQ(r.stop_reason, StopReason::invariant);
  EXPECT_EQ(r.ticks, 4u);
  EXPECT_EQ(h.writes, 4u);
  EXPECT_EQ(h.fail_safes, 1u);
  EXPECT_EQ(h.sent_force, 0.0) << "fail_safe overrides what write sent";
  expect_no_violation(r);
}

TEST(HapticInvariant, AFailureInOnStartRunsNoTick) {
  Planted h;
  h.where = Phase::on_start;
  const LoopReport r = run_planted(h);
  EXPECT_EQ(r.stop_reason, StopReason::invariant);
  EXPECT_EQ(r.ticks, 0u);
  EXPECT_EQ(h.reads, 0u);
  EXPECT_EQ(h.fail_safes, 1u);
  EXPECT_EQ(r.invariant_failure, failed_at(h.line) + "where != Phase::on_start (warm-up)");
}

TEST(HapticInvariant, EachLoopHasItsOwnLatchAndTheThreadIsUnmarkedAfter) {
  Planted failing;
  failing.where = Phase::evaluate;
  failing.fail_at = 0;
  EXPECT_EQ(run_planted(failing).stop_reason, StopReason::invariant);
  Planted fine;
  const LoopReport r = run_planted(fine, 50);
  EXPECT_EQ(r.stop_reason, StopReason::tick_limit);
  EXPECT_EQ(r.ticks, 50u);
  EXPECT_TRUE(r.invariant_failure.empty());
  EXPECT_EQ(fine.fail_safes, 0u);
  // A run that ends well ends with its final command (TickHandler::on_stop).
  EXPECT_EQ(fine.on_stops, 1u);
  EXPECT_EQ(fine.sent_force, 0.0);
  EXPECT_EQ(failing.on_stops, 0u) << "after fail_safe, nothing more is sent";
  EXPECT_EQ(vfix::check::thread_latch(), nullptr);
}

// An engine invariant that stands in real code: a SnapshotCell reader that
// was moved from (so holds no slot) used on the haptic thread.
struct Stiffness {
  double n_per_m = 800;
};

struct SnapshotUser : vfix::TickHandler {
  explicit SnapshotUser(vfix::SnapshotCell<Stiffness>& cell) : reader(cell.reader()) {}
  vfix::SnapshotCell<Stiffness>::Reader reader;
  vfix::SnapshotCell<Stiffness>::Reader moved_to;
  std::atomic<uint64_t> nulls{0};
  double force = 0;
  void read(const TickContext&) noexcept override {}
  void evaluate(const TickContext& c) noexcept override {
    // The bug: the reader is handed over mid-run and the old one used.
    if (c.index == 20) moved_to = std::move(reader);
    const Stiffness* m = reader.acquire();
    if (m == nullptr) {  // the null path only has to reach the end of the tick
      nulls.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    force = 1e-3 * m->n_per_m;
    reader.release();
  }
  void write(const TickContext&) noexcept override {}
  void fail_safe(const TickContext&) noexcept override { force = 0; }
};

TEST(HapticInvariant, AnUnregisteredSnapshotReaderOnTheHapticThreadStopsTheLoop) {
  vfix::SnapshotCell<Stiffness> cell(std::make_unique<Stiffness>(), 2);
  SnapshotUser user(cell);
  LoopConfig c;
  c.rate_hz = 5000;
  c.max_ticks = 1000;
  HapticLoop loop(c);
  const LoopReport r = loop.run(user);
  EXPECT_EQ(r.stop_reason, StopReason::invariant);
  EXPECT_EQ(r.ticks, 21u);
  EXPECT_EQ(user.nulls.load(), 1u);
  EXPECT_EQ(user.force, 0.0);
  EXPECT_NE(r.invariant_failure.find("invariant failed at engine/core/snapshot.hpp:"),
            std::string::npos)
      << r.invariant_failure;
  EXPECT_NE(r.invariant_failure.find("slot_ != nullptr (acquire() on a SnapshotCell reader"),
            std::string::npos)
      << r.invariant_failure;
  expect_no_violation(r);
}

}  // namespace
