// What the haptic thread tells the rest of the process about each tick: the
// devices' tool poses and forces, the commanded master force, the composed
// elements, each fixture's share, the active mode, and every button press
// since a reader last looked. Written once per tick by the scene (wait-free,
// no allocation), read by several threads at their own rates: the
// behaviour-selection thread's rules (~100 Hz), the terminal's status line
// (a few Hz), the live view's decimator (display rate), and the session
// after the run.
//
// The snapshot is a "latest" cell with one writer and up to kReaders
// readers, each with a reader slot of its own. There are kReaders + 2
// sample slots: the one published last, one per reader holding a slot (a
// hazard), and at least one free, so the writer always finds a slot no
// reader holds and never waits. A reader announces the slot it is about to
// copy (its hazard), then checks that slot is still the latest; if the
// writer published meanwhile it tries again. The writer copies a sample
// once, whatever the number of readers (one triple buffer per reader would
// copy it once per reader), and its cost is that copy plus kReaders
// atomic loads. Presses are accumulated with fetch_or, so a press shorter
// than the reader's period is never lost.
#pragma once

#include <atomic>
#include <cstdint>

#include <vfix/abi.h>
#include <vfix/frames.hpp>

namespace vfix {

// The most composed elements a sample carries (a vfix_vf_element is 36
// doubles): a tick that composed more copies the first ones and says how
// many there were (element_total).
inline constexpr uint32_t kMaxTelemetryElements = 16;
// The most fixtures (leaves of the composition, by leaf index) a sample
// attributes force to.
inline constexpr uint32_t kMaxTelemetryFixtures = 16;
// element_leaf of an element no fixture produced (a behaviour's).
inline constexpr uint16_t kTelemetryNoLeaf = 0xFFFF;

// A fixture leaf's part of the tick (TeleopScene's FixtureTick).
struct TelemetryFixture {
  Vec3 f_W = Vec3::Zero();  // N, its rendered elements' force alone (saturated as if alone); 0 unchosen
  bool active = false;      // it returned an element this tick
  bool chosen = false;      // its elements are in the composed output (a priority picks one child)
};

struct TelemetrySample {
  uint64_t tick = 0;
  double t = 0;              // s, the tick's scheduled time
  Vec3 master_p_W = Vec3::Zero();   // m, master tool position
  Vec3 master_v_W = Vec3::Zero();   // m/s
  Vec3 master_f_W = Vec3::Zero();   // N, the force commanded to the master
  double master_R_WT[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, the tool's axes in W
  Vec3 slave_p_W = Vec3::Zero();    // m (zero without a slave)
  Vec3 slave_v_W = Vec3::Zero();    // m/s
  Vec3 slave_f_W = Vec3::Zero();    // N, the slave's measured force on its tool
  double slave_R_WT[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  uint32_t master_buttons = 0;      // VFIX_BUTTON_* held now
  uint32_t slave_buttons = 0;
  uint32_t mode = ~0u;              // the active mode's index (ModeSet::kNone: none)
  double t_mode_entered = 0;        // s
  bool master_silent = false, slave_silent = false, has_slave = false;
  bool ramping = false;             // a mode switch's ramp is under way

  // The elements rendered on the master this tick, in the composition's
  // order: elements[0, element_count) are valid (the rest are stale).
  uint32_t element_total = 0;       // composed this tick (may exceed the cap)
  uint32_t element_count = 0;       // copied: min(element_total, kMaxTelemetryElements)
  vfix_vf_element elements[kMaxTelemetryElements];
  uint16_t element_leaf[kMaxTelemetryElements];  // the fixture leaf of each, or kTelemetryNoLeaf

  // Each fixture leaf's part, by leaf index (the composition's
  // leaf_label(k)): fixtures[0, fixture_count) are valid.
  uint32_t fixture_count = 0;
  TelemetryFixture fixtures[kMaxTelemetryFixtures];
};

class Telemetry {
 public:
  // The readers' slots. Each thread that reads uses its own; one slot is
  // read by one thread at a time.
  static constexpr uint32_t kReaders = 4;
  static constexpr uint32_t kRules = 0;   // the behaviour-selection thread, then the session
  static constexpr uint32_t kStatus = 1;  // the terminal's status line (main thread)
  static constexpr uint32_t kView = 2;    // the live view's decimator
  static constexpr uint32_t kSpare = 3;   // tests, tools

  // [haptic] Publish this tick's sample; record button presses (bits that
  // went 0 -> 1 since the previous publish).
  void publish(const TelemetrySample& sample) noexcept;

  // [haptic] The two halves of publish, for a writer that fills the slot in
  // place rather than copying a sample built elsewhere: begin returns a slot
  // no reader holds (its contents are an older tick's: set every field the
  // readers use), commit makes it the latest. No other call in between.
  TelemetrySample& begin_publish() noexcept;
  void commit_publish() noexcept;

  // [the reader slot's thread] The latest sample; false when none was
  // published yet (`out` untouched). Returns the same sample again if no
  // tick ran since. Lock-free (retries only while the writer publishes
  // between its two loads); never makes the writer wait.
  bool latest(TelemetrySample& out, uint32_t reader = kRules) noexcept;

  // [any thread] The press edges since the last take, and clears them.
  uint32_t take_master_presses() noexcept { return master_presses_.exchange(0); }
  uint32_t take_slave_presses() noexcept { return slave_presses_.exchange(0); }

  // [any thread] Samples published so far.
  uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }

 private:
  static constexpr uint32_t kSlots = kReaders + 2;
  static constexpr uint32_t kNone = ~0u;
  TelemetrySample slots_[kSlots];
  std::atomic<uint32_t> latest_{kNone};
  std::atomic<uint32_t> hazard_[kReaders] = {kNone, kNone, kNone, kNone};
  uint32_t writing_ = 0;                                        // writer only
  uint32_t prev_master_buttons_ = 0, prev_slave_buttons_ = 0;  // writer only
  std::atomic<uint32_t> master_presses_{0}, slave_presses_{0};
  std::atomic<uint64_t> published_{0};
};

}  // namespace vfix
