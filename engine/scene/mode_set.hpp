// The behaviour modes of a scene and the switches between them (the paper's
// section 2: the Behavior Selection process "communicates with the TeleOp
// process to inform it of changes in desired behavior").
//
// Two phases, as ros2_control's mode switches: a request is made on any
// thread (an atomic store, never blocking), and performed by the haptic
// thread at the start of a tick, so a behaviour is never changed while it is
// evaluated. A request made while a ramp is running waits for the ramp's end;
// the latest request wins.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vfix {

namespace plugin {
class BehaviorInstance;
}
using plugin::BehaviorInstance;

class ModeSet {
 public:
  static constexpr uint32_t kMaxModes = 64;
  static constexpr uint32_t kNone = ~0u;

  // [main] ramp_time_s > 0: how long a switch blends the old behaviour's
  // output into the new one's (and the first mode's in from zero force).
  explicit ModeSet(double ramp_time_s = 0.5);

  // Which fixtures a mode's master renders: a node of the scene's
  // composition (render/composition.hpp), or none at all.
  static constexpr uint32_t kSceneFixtures = ~0u;  // the composition's root
  static constexpr uint32_t kNoFixtures = ~0u - 1;

  // [main, before the loop] Add a mode; its index, or nullopt (with a
  // reason) for a duplicate name or more than kMaxModes. The first mode added
  // is the one the scene starts in unless request() says otherwise.
  // `fixtures`: kSceneFixtures, kNoFixtures or a composition node id.
  std::optional<uint32_t> add(std::string name, BehaviorInstance& behavior,
                              std::string* error);
  std::optional<uint32_t> add(std::string name, BehaviorInstance& behavior, uint32_t fixtures,
                              std::string* error);
  uint32_t fixtures(uint32_t index) const { return modes_.at(index).fixtures; }

  uint32_t size() const noexcept { return static_cast<uint32_t>(modes_.size()); }
  std::optional<uint32_t> find(std::string_view name) const noexcept;
  const std::string& name(uint32_t index) const { return modes_.at(index).name; }
  BehaviorInstance& behavior(uint32_t index) const { return *modes_.at(index).behavior; }
  double ramp_time() const noexcept { return ramp_time_s_; }

  // [any thread] Ask for a switch to `index` (takes effect between ticks);
  // false for an unknown index.
  bool request(uint32_t index) noexcept;
  bool request(std::string_view name) noexcept;

  // [any thread] The mode the haptic thread runs now (kNone before the first
  // tick), how many modes it entered (the first included), and the modes
  // that said done.
  uint32_t active() const noexcept { return active_.load(std::memory_order_acquire); }
  uint64_t switches() const noexcept { return switches_.load(std::memory_order_acquire); }
  bool done(uint32_t index) const noexcept {
    return index < kMaxModes && ((done_.load(std::memory_order_acquire) >> index) & 1u) != 0;
  }

  // [haptic] What the scene calls.
  uint32_t requested() const noexcept { return requested_.load(std::memory_order_acquire); }
  void publish_active(uint32_t index) noexcept;
  void publish_done(uint32_t index, bool done) noexcept;

 private:
  struct Mode {
    std::string name;
    BehaviorInstance* behavior;
    uint32_t fixtures = kSceneFixtures;
  };
  std::vector<Mode> modes_;
  double ramp_time_s_;
  std::atomic<uint32_t> requested_{0};
  std::atomic<uint32_t> active_{kNone};
  std::atomic<uint64_t> switches_{0};
  std::atomic<uint64_t> done_{0};
};

}  // namespace vfix
