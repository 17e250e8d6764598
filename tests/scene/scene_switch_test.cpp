// A generation swapped in while the haptic loop runs (scene/scene_switch.hpp),
// as `vfix run --watch` does on a reload: the loop's own haptic thread (in
// simulated time, see run_swap), the simulated devices and the built
// plugins; the main thread builds the
// next generation (a stronger surface-following force), offers it, waits
// for the haptic thread's acknowledgement and destroys the old one while
// the loop goes on.
//   - the swap happens, between two ticks, and no tick allocates, locks or
//     throws (the rt guard);
//   - with the hand-over and the mode ramp, the master force does not step
//     at the swap; the same swap with a ramp shorter than a tick (what an
//     abrupt swap does) steps by the change of force.
// TSan runs this one (label concurrency): the protocol's happens-before is
// what makes destroying the old generation safe.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "loop/haptic_loop.hpp"
#include "scene/scene_build.hpp"
#include "scene/scene_switch.hpp"
#include "scene/telemetry.hpp"
#include "specs.hpp"

#include "../support/wait.hpp"

namespace vfix::scenetest {
namespace {

// Records each tick's commanded master force and generation, into memory
// allocated before the loop starts (the recording must not allocate
// either). The test's scaffolding, not the protocol's: at tick `swap_at`,
// before the switch's read, it waits until the main thread has made its
// offer, so that the swap lands on the same tick of the same trajectory
// whatever the machine (the force steps measured depend on where the hand
// is when it lands). The main thread builds generation 2 while generation 1
// runs up to there; the offer, the acknowledgement and the destruction of
// the old generation are as in a reload.
class Recorder final : public TickHandler {
 public:
  struct Tick {
    double t = 0;
    Vec3 f = Vec3::Zero();
    uint64_t generation = 0;
  };
  Recorder(SceneSwitch& sw, std::size_t capacity, uint64_t swap_at)
      : sw_(sw), ticks_(capacity), swap_at_(swap_at) {}
  void on_start() override { sw_.on_start(); }
  void read(const TickContext& ctx) noexcept override {
    if (ctx.index == swap_at_)
      while (!offered.load(std::memory_order_acquire) && !abandon.load(std::memory_order_acquire))
        std::this_thread::yield();
    sw_.read(ctx);
  }
  void evaluate(const TickContext& ctx) noexcept override { sw_.evaluate(ctx); }
  void write(const TickContext& ctx) noexcept override {
    sw_.write(ctx);
    const std::size_t n = count_.load(std::memory_order_relaxed);
    if (n == ticks_.size()) return;
    ticks_[n] = Tick{ctx.t, as_vec3(sw_.current().master_command().f_T_W), sw_.running()};
    count_.store(n + 1, std::memory_order_release);
  }
  // [any] Ticks recorded so far.
  std::size_t recorded() const noexcept { return count_.load(std::memory_order_acquire); }
  // [main, after the loop]
  std::vector<Tick> ticks() const {
    return {ticks_.begin(), ticks_.begin() + static_cast<std::ptrdiff_t>(count_.load())};
  }
  // [main] The offer is made (or will not be: abandon).
  std::atomic<bool> offered{false}, abandon{false};

 private:
  SceneSwitch& sw_;
  std::vector<Tick> ticks_;
  const uint64_t swap_at_;
  std::atomic<std::size_t> count_{0};
};

struct SwapRun {
  LoopReport report;
  std::vector<Recorder::Tick> ticks;
  uint64_t swaps = 0;
  uint64_t old_ticks = 0, new_ticks = 0;
  double step_at_swap = 0;     // N, the largest |f(k) - f(k-1)| from the swap to its ramp's end
  double step_before = 0;      // N, the largest over the 0.1 s before the swap
};

// Runs generation 1 (surface following at 0.3 N) for 1.5 s, long enough to
// be in steady contact, then swaps in generation 2 (1.5 N, ramp `ramp_s`).
// The loop runs in simulated time (ticks back to back, each one period
// later): the haptic thread is real and concurrent with the main thread's
// offer, acknowledgement and destruction (what TSan checks), but a loaded
// machine cannot re-phase it. A real-time loop that misses deadlines jumps
// several periods in one tick, and the force steps measured per tick then
// grew with the machine's load (0.06 to 0.19 N instead of 0.02 N).
SwapRun run_swap(double ramp_s) {
  plugin::Registry registry;
  registry.scan_directory(VFIX_BUILD_PLUGIN_DIR);
  const double rate_hz = 2000;
  SceneSpec first = base_spec(0.3);
  first.modes.push_back(
      ModeSpec{"follow", plugin("position_following", {}, at(9)), 0u});
  SceneSpec second = base_spec(1.5);
  second.modes = first.modes;
  second.ramp_s = ramp_s;

  Telemetry telemetry;
  BuildError error;
  std::optional<BuiltScene> built = build_scene(first, registry, &telemetry, &error);
  EXPECT_TRUE(built) << error.message;
  if (!built) return {};
  EXPECT_TRUE(built->devices->activate(&error)) << error.message;
  std::unique_ptr<SceneGeneration> old_gen = std::move(built->generation);

  const auto ticks_of = [&](double seconds) { return static_cast<std::size_t>(seconds * rate_hz); };
  SceneSwitch sw(old_gen->scene(), 1);
  Recorder recorder(sw, ticks_of(1.5 + ramp_s + 0.4) + 1000, ticks_of(1.5));
  LoopConfig config;
  config.rate_hz = rate_hz;
  config.sim_time = true;
  HapticLoop loop(config);
  SwapRun out;
  std::thread runner([&] { out.report = loop.run(recorder); });

  // Build generation 2 here while generation 1 runs (it settles into
  // contact over its first 1.5 s of ticks), offer it, and wait for the
  // acknowledgement.
  std::shared_ptr<SceneModels> models = load_models(second, &error);
  EXPECT_TRUE(models) << error.message;
  std::unique_ptr<SceneGeneration> next =
      models ? SceneGeneration::build(second, registry, *built->devices, models, &telemetry, &error)
             : nullptr;
  EXPECT_TRUE(next) << error.message;
  if (next) {
    EXPECT_TRUE(sw.offer(next->scene(), 2));
    EXPECT_FALSE(sw.offer(next->scene(), 3)) << "one offer at a time";
    recorder.offered.store(true, std::memory_order_release);
    EXPECT_TRUE(test::wait_until([&] { return sw.running() == 2; }, 60.0))
        << "the haptic thread did not take the offer within 60 s";
    EXPECT_EQ(sw.running(), 2u);
    EXPECT_EQ(&sw.current(), &next->scene());
    // Acknowledged: the old generation goes, with the loop running.
    out.old_ticks = old_gen->scene().stats().ticks;
    old_gen.reset();
    // The ramp and 0.4 s more of generation 2's ticks (the recording
    // holds exactly that much past the swap tick, then stops).
    const std::size_t until = ticks_of(1.5) + ticks_of(ramp_s + 0.4);
    EXPECT_TRUE(test::wait_until([&] { return recorder.recorded() >= until; }, 120.0))
        << "generation 2 ran " << recorder.recorded() << " of " << until << " ticks in 120 s";
  }
  recorder.abandon.store(true, std::memory_order_release);
  loop.request_stop();
  runner.join();
  out.swaps = sw.swaps();
  if (next) out.new_ticks = next->scene().stats().ticks;
  out.ticks = recorder.ticks();

  std::size_t swap = 0;
  while (swap < out.ticks.size() && out.ticks[swap].generation != 2) ++swap;
  if (swap == 0 || swap >= out.ticks.size()) {
    ADD_FAILURE() << "no swap recorded";
    return out;
  }
  // The window: the swap tick to the ramp's end and a few ticks more.
  const std::size_t window = static_cast<std::size_t>(ramp_s * rate_hz) + 10;
  auto step = [&](std::size_t k) { return (out.ticks[k].f - out.ticks[k - 1].f).norm(); };
  for (std::size_t k = swap; k < std::min(out.ticks.size(), swap + window); ++k)
    out.step_at_swap = std::max(out.step_at_swap, step(k));
  const std::size_t before = static_cast<std::size_t>(0.1 * rate_hz);
  for (std::size_t k = swap > before ? swap - before : 1; k < swap; ++k)
    out.step_before = std::max(out.step_before, step(k));
  return out;
}

void expect_realtime(const LoopReport& r) {
  ASSERT_TRUE(r.rt_guard.available) << "the test links the interposer; counting must work";
  EXPECT_EQ(r.rt_guard.allocations, 0u);
  EXPECT_EQ(r.rt_guard.frees, 0u);
  if (r.rt_guard.locks_counted) {
    EXPECT_EQ(r.rt_guard.locks, 0u);
  }
  if (r.rt_guard.throws_counted) {
    EXPECT_EQ(r.rt_guard.throws, 0u);
  }
}

TEST(SceneSwitch, ANewGenerationTakesOverBetweenTwoTicksWithoutAStep) {
  const SwapRun ramped = run_swap(0.5);
  ASSERT_FALSE(HasFailure());
  EXPECT_EQ(ramped.swaps, 1u);
  EXPECT_GT(ramped.old_ticks, 0u);
  EXPECT_GT(ramped.new_ticks, 0u);
  // Every tick ran in one generation or the other.
  EXPECT_EQ(ramped.old_ticks + ramped.new_ticks, ramped.report.ticks);
  expect_realtime(ramped.report);

  const SwapRun abrupt = run_swap(1e-4);  // shorter than a tick
  ASSERT_FALSE(HasFailure());
  EXPECT_EQ(abrupt.swaps, 1u);
  expect_realtime(abrupt.report);

  std::printf("largest master force step per tick at the swap (0.3 N -> 1.5 N surface "
              "following): ramped %.4f N (%.4f N in the 0.1 s before it), abrupt %.4f N "
              "(%.4f N before it)\n",
              ramped.step_at_swap, ramped.step_before, abrupt.step_at_swap, abrupt.step_before);
  // The new generation pulls harder: an abrupt swap steps by the change,
  EXPECT_GT(abrupt.step_at_swap, 0.5);
  // and the ramped one spreads over the ramp: no larger a step than the
  // scene's own from tick to tick, and a small fraction of the abrupt one.
  EXPECT_LT(ramped.step_at_swap, 0.05);
  EXPECT_LT(ramped.step_at_swap, ramped.step_before);
  EXPECT_LT(ramped.step_at_swap, abrupt.step_at_swap / 10);
}

}  // namespace
}  // namespace vfix::scenetest
