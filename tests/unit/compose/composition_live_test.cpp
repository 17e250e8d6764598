// The live readers of what a composition and a plugin's rt tally count (the
// live view's warnings, engine/cli/live_warnings.hpp): read on one thread
// while another evaluates, as the session's main thread reads them while
// the haptic thread ticks. Under TSan (label concurrency) this is the test
// that the counters are shared without a data race; everywhere, that the
// figures read are never past the evaluations and end at the final ones.
#include "plugin/rt_tally.hpp"
#include "render/composition.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace vfix::render {
namespace {

// Returns one element while `on` is set, none otherwise.
struct Source {
  std::atomic<bool> on{true};
  static uint32_t eval(void* self, const vfix_fixture_input&, vfix_vf_element* out,
                       uint32_t capacity) noexcept {
    if (!static_cast<Source*>(self)->on.load(std::memory_order_relaxed) || capacity == 0) return 0;
    vfix_vf_element e{};
    for (int i = 0; i < 9; i += 4) e.R_WC[i] = 1;
    e.k_pos[2] = e.k_neg[2] = 100;
    out[0] = e;
    return 1;
  }
  ElementSource source() { return ElementSource{this, &Source::eval}; }
};

TEST(CompositionLive, CountsReadWhileAnotherThreadEvaluates) {
  Source first, second;
  Composition c;
  const Composition::NodeId p = c.priority({c.leaf(first.source(), "a"), c.leaf(second.source(), "b")});
  constexpr int kTicks = 20000;
  std::atomic<bool> done{false}, reading{false};
  std::thread haptic([&] {
    // Starts once the reader reads, so that the two overlap.
    while (!reading.load(std::memory_order_acquire)) std::this_thread::yield();
    vfix_fixture_input in{};
    in.struct_size = sizeof in;
    for (int i = 0; i < 9; i += 4) in.R_WT[i] = 1;
    std::vector<vfix_vf_element> out(4);
    for (int i = 0; i < kTicks; ++i) {
      first.on.store(i % 4 != 0, std::memory_order_relaxed);  // b is chosen on every 4th
      c.evaluate_observed(p, in, out);
    }
    done.store(true, std::memory_order_release);
  });
  uint64_t last_a = 0, looks = 0;
  reading.store(true, std::memory_order_release);
  do {
    const uint64_t a = c.priority_chosen_now(p, 0);
    const uint64_t b = c.priority_chosen_now(p, 1);
    const uint64_t n = c.priority_evaluations_now(p);
    EXPECT_GE(a, last_a);
    EXPECT_LE(a + b, n + 1) << "a choice read after its evaluation is at most a tick ahead";
    last_a = a;
    ++looks;
  } while (!done.load(std::memory_order_acquire));
  haptic.join();
  EXPECT_GT(looks, 0u);
  EXPECT_EQ(c.priority_evaluations_now(p), static_cast<uint64_t>(kTicks));
  EXPECT_EQ(c.priority_chosen_now(p, 0), c.priority_chosen(p)[0]);
  EXPECT_EQ(c.priority_chosen_now(p, 1), static_cast<uint64_t>(kTicks / 4));
  EXPECT_EQ(c.priority_chosen_now(p, 0, true), 0u) << "the elements have a stiffness: not inert";
  EXPECT_EQ(c.priority_chosen_now(p, 2), 0u) << "no third child";
}

TEST(CompositionLive, AnRtTallyReadWhileItsThreadCalls) {
  plugin::RtTally tally;
  std::atomic<bool> done{false}, reading{false};
  std::thread haptic([&] {
    while (!reading.load(std::memory_order_acquire)) std::this_thread::yield();
    // Unarmed, so every call adds zero: what is tested is the sharing.
    for (int i = 0; i < 20000; ++i) tally.after(plugin::RtTally::before());
    done.store(true, std::memory_order_release);
  });
  reading.store(true, std::memory_order_release);
  do {
    EXPECT_FALSE(rt::any(tally.counts_now()));
  } while (!done.load(std::memory_order_acquire));
  haptic.join();
  EXPECT_TRUE(tally.counts_now() == tally.counts());
}

}  // namespace
}  // namespace vfix::render
