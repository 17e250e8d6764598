// What the haptic thread tells the rest of the process about each tick: the
// devices' tool states, the commanded master force, the active mode, and
// every button press since the reader last looked. Written once per tick by
// the scene (wait-free, no allocation), read by the behaviour-selection
// thread's rules (~100 Hz) and by reports.
//
// The snapshot is a triple buffer: the writer fills a back slot and swaps it
// with the middle one; the reader swaps the middle one out when it is
// fresher. Neither waits; the reader always gets one whole tick. Presses are
// accumulated with fetch_or, so a press shorter than the reader's period is
// never lost.
#pragma once

#include <atomic>
#include <cstdint>

#include <vfix/frames.hpp>

namespace vfix {

struct TelemetrySample {
  uint64_t tick = 0;
  double t = 0;              // s, the tick's scheduled time
  Vec3 master_p_W = Vec3::Zero();   // m, master tool position
  Vec3 master_v_W = Vec3::Zero();   // m/s
  Vec3 master_f_W = Vec3::Zero();   // N, the force commanded to the master
  Vec3 slave_p_W = Vec3::Zero();    // m (zero without a slave)
  Vec3 slave_v_W = Vec3::Zero();    // m/s
  Vec3 slave_f_W = Vec3::Zero();    // N, the slave's measured force on its tool
  uint32_t master_buttons = 0;      // VFIX_BUTTON_* held now
  uint32_t slave_buttons = 0;
  uint32_t mode = ~0u;              // the active mode's index (ModeSet::kNone: none)
  double t_mode_entered = 0;        // s
  bool master_silent = false, slave_silent = false, has_slave = false;
};

class Telemetry {
 public:
  // [haptic] Publish this tick's sample; record button presses (bits that
  // went 0 -> 1 since the previous publish).
  void publish(const TelemetrySample& sample) noexcept;

  // [one reader thread] The latest sample; false when none was published yet
  // (`out` untouched). Returns the same sample again if no tick ran since.
  bool latest(TelemetrySample& out) noexcept;

  // [any thread] The press edges since the last take, and clears them.
  uint32_t take_master_presses() noexcept { return master_presses_.exchange(0); }
  uint32_t take_slave_presses() noexcept { return slave_presses_.exchange(0); }

 private:
  static constexpr uint32_t kFresh = 4;  // bit in middle_: a slot not yet read
  TelemetrySample slots_[3];
  uint32_t back_ = 0, front_ = 2;        // writer's and reader's own slots
  std::atomic<uint32_t> middle_{1};      // slot index | kFresh
  uint32_t prev_master_buttons_ = 0, prev_slave_buttons_ = 0;  // writer only
  std::atomic<uint32_t> master_presses_{0}, slave_presses_{0};
  bool any_ = false;                     // reader only: a sample was seen
};

}  // namespace vfix
