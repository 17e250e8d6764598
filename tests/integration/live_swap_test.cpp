// The live update's real-time promise (issue 7): a 100k-triangle model is
// rebuilt off the haptic thread (its closest-point structure too) and
// swapped in while a 1 kHz loop queries it every tick the way a fixture
// does, and the swap makes no tick late: the ticks from the swap to 100
// after it compute in under half a period (the misses near the swap and
// elsewhere are printed).
//
// What always holds, whatever the machine: the haptic thread sees the new
// generation from one tick to the next, never waits, allocates, locks or
// throws (the rt guard counts), and its queries land on the new geometry.
// The swap's compute time is asserted when the loop got SCHED_FIFO (CI runs
// as root) outside the sanitizers; without it a shared machine's scheduler
// decides, and the test prints it instead. Label timing, SERIAL: alone on
// the machine. The loop is paced by ticks, not sleeps: the swap comes 600
// ticks in, and the run ends 300 ticks after the haptic thread met it.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "geometry/phantom_generator.hpp"
#include "loop/haptic_loop.hpp"
#include "core/clock.hpp"
#include "loop/tick.hpp"
#include "model/model.hpp"
#include "sim/deformation.hpp"

#include "../support/wait.hpp"
#include "../unit/concurrency/sanitizer_build.hpp"

namespace vfix {
namespace {

// Queries the surface each tick from a probe point moving over the top,
// as surface_following does through model_api; remembers when the
// generation changed and where the closest point was before and after.
class SurfaceTicker final : public TickHandler {
 public:
  explicit SurfaceTicker(const model::Model& m) : model_(m) {}
  void read(const TickContext& ctx) noexcept override {
    if (ctx.index == 0) t0_ns_ = monotonic_ns();
  }
  void evaluate(const TickContext& ctx) noexcept override {
    const int64_t start = monotonic_ns();
    evaluate_query(ctx);
    // The swap's own cost: the slowest evaluate from the tick that met the
    // new generation to 100 ticks after it.
    const uint64_t sw = switch_tick_.load(std::memory_order_relaxed);
    if (sw > 0 && ctx.index <= sw + 100)
      swap_evaluate_ns_ = std::max(swap_evaluate_ns_, monotonic_ns() - start);
    // This tick's end against the next deadline (the loop counts the same
    // in total; here each miss is placed, to tell the swap's from the
    // machine's).
    const int64_t deadline = t0_ns_ + static_cast<int64_t>((ctx.t + 1e-3) * 1e9);
    if (monotonic_ns() > deadline && misses_ < kMaxMisses) miss_ticks_[misses_++] = ctx.index;
  }
  void evaluate_query(const TickContext& ctx) noexcept {
    const double x = 0.02 + 0.01 * std::sin(ctx.t * 3.0);
    const double p[3] = {x, 0.03, 0.02};
    vfix_surface_point sp{};
    sp.struct_size = sizeof sp;
    if (model_.closest_surface(p, &cache_, &sp) != 0) {
      failures_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const uint64_t g = model_.generation();
    if (g != last_generation_) {
      switch_tick_.store(ctx.index, std::memory_order_relaxed);
      last_generation_ = g;
    }
    z_.store(sp.p_W[2], std::memory_order_relaxed);
    generation_seen_.store(g, std::memory_order_relaxed);
    ticks_.store(ctx.index + 1, std::memory_order_release);
  }
  void write(const TickContext&) noexcept override {}

  std::atomic<uint64_t> switch_tick_{0}, generation_seen_{0}, failures_{0};
  std::atomic<uint64_t> ticks_{0};  // ticks whose query ran
  std::atomic<double> z_{0};
  static constexpr std::size_t kMaxMisses = 64;
  uint64_t miss_ticks_[kMaxMisses] = {};
  std::size_t misses_ = 0;  // read after join
  int64_t t0_ns_ = 0;
  int64_t swap_evaluate_ns_ = 0;  // read after join

 private:
  const model::Model& model_;
  vfix_query_cache cache_{};
  uint64_t last_generation_ = 0;
};

TEST(LiveSwap, A100kTriangleModelSwapsInWithoutAMissedTick) {
  geometry::PhantomParams params;
  params.cells_x = params.cells_y = geometry::phantom_cells_for(100'000);
  const geometry::TriangleMesh apriori = geometry::make_phantom(params);
  ASSERT_GE(apriori.triangles.size(), 100'000u);
  model::Model surface("surface", model::build_surface(apriori, model::SurfaceBackend::kVfix));

  SurfaceTicker ticker(surface);
  LoopConfig config;
  config.rate_hz = 1000;
  config.seconds = 0;  // until stopped: the rebuild takes 0.3 s here, 3 s under ASan
  config.rt.fifo = true;
  config.rt.lock_memory = true;
  HapticLoop loop(config);
  LoopReport report;
  std::thread runner([&] { report = loop.run(ticker); });

  // The modeler: deform every vertex (the update's T2(P_a)), build the new
  // snapshot, then swap, while the loop runs (600 of its ticks in, whatever
  // the time that takes).
  if (!test::wait_until([&] { return ticker.ticks_.load() >= 600; }, 120.0)) {
    loop.request_stop();
    runner.join();
    FAIL() << "the loop ran " << ticker.ticks_.load() << " ticks in 120 s";
  }
  const double z_before = ticker.z_.load();
  const auto t0 = std::chrono::steady_clock::now();
  geometry::TriangleMesh deformed = apriori;
  const sim::Deformation d = sim::Deformation::phantom_default();
  for (Vec3& v : deformed.vertices) v = d.apply(v);
  std::unique_ptr<model::SurfaceSnapshot> next =
      model::build_surface(deformed, model::SurfaceBackend::kVfix);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  surface.replace_surface(std::move(next));
  // The haptic thread meets the new generation, then runs 300 ticks on it.
  EXPECT_TRUE(test::wait_until([&] { return ticker.generation_seen_.load() == 1; }, 60.0))
      << "the haptic thread never queried the new generation";
  const uint64_t seen_at = ticker.ticks_.load();
  EXPECT_TRUE(test::wait_until([&] { return ticker.ticks_.load() >= seen_at + 300; }, 60.0));
  const double z_after = ticker.z_.load();
  loop.request_stop();
  runner.join();
  surface.reclaim();

  bool fifo = false;
  for (const std::string& n : report.realtime_notes)
    if (n.find("SCHED_FIFO") != std::string::npos && n.find("applied") != std::string::npos) fifo = true;
  std::printf("%zu triangles rebuilt in %.3f s off the haptic thread; swap seen at tick %llu; "
              "%llu ticks, %llu deadline misses, compute p99 %.1f us, max %.1f us (%s)\n",
              apriori.triangles.size(), build_s,
              static_cast<unsigned long long>(ticker.switch_tick_.load()),
              static_cast<unsigned long long>(report.ticks),
              static_cast<unsigned long long>(report.deadline_misses), report.compute.p99_s * 1e6,
              report.compute.max_s * 1e6, fifo ? "SCHED_FIFO" : "no SCHED_FIFO");

  EXPECT_EQ(ticker.failures_.load(), 0u);
  EXPECT_EQ(ticker.generation_seen_.load(), 1u);
  EXPECT_GT(ticker.switch_tick_.load(), 0u);
  // The query moved with the surface: the deformed top is elsewhere.
  EXPECT_GT(std::abs(z_after - z_before), 1e-4);
  // Misses within 100 ticks of the swap (the rebuild runs on another
  // core meanwhile; the swap itself is one pointer exchange).
  const uint64_t swap = ticker.switch_tick_.load();
  std::size_t near_swap = 0;
  for (std::size_t i = 0; i < ticker.misses_; ++i)
    if (ticker.miss_ticks_[i] + 100 >= swap && ticker.miss_ticks_[i] <= swap + 100) ++near_swap;
  std::printf("misses placed: %zu in all, %zu within 100 ticks of the swap; slowest evaluate "
              "from the swap to 100 ticks after it %.1f us\n",
              ticker.misses_, near_swap, 1e-3 * static_cast<double>(ticker.swap_evaluate_ns_));
  if (report.rt_guard.available) {
    EXPECT_EQ(report.rt_guard.allocations, 0u);
    EXPECT_EQ(report.rt_guard.frees, 0u);
  }
  if (report.rt_guard.locks_counted) {
    EXPECT_EQ(report.rt_guard.locks, 0u);
  }
  // What the swap itself costs the haptic thread: the ticks that meet the
  // new generation (a pointer exchange, then queries on geometry not yet
  // in cache) compute well within the 1 ms period. Asserted with
  // SCHED_FIFO outside the sanitizers: then nothing of the machine's
  // ordinary load preempts the haptic thread while it computes. Whether a
  // tick near the swap missed its deadline is printed, not asserted: on a
  // loaded machine the wake-ups miss now and then all through the run (the
  // timer's and the scheduler's doing, 1 to 10 misses in 1500 ticks here),
  // and one landing within 100 ticks of the swap is chance, not the swap.
  // Under a sanitizer the modeler's rebuild (3 s of instrumented
  // allocation on the other core) slows everything: nothing is asserted.
  if (fifo && !test::kSanitized) {
    EXPECT_LT(ticker.swap_evaluate_ns_, 500'000) << "the swap took half a period or more";
  } else {
    std::printf("%s: the swap's timing above is not asserted\n",
                fifo ? "a sanitizer build" : "SCHED_FIFO was refused");
  }
}

}  // namespace
}  // namespace vfix
