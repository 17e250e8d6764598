// The haptic loop's handler for a session whose scene can be replaced while
// it runs (`vfix run --watch`): it forwards each tick to the current
// TeleopScene and, between two ticks, swaps in a new generation the main
// thread has built.
//
// Protocol (one offer at a time):
//   main    builds the next generation (allocates, loads, creates plugins),
//           then offer(next, id): a release store of the pointer.
//   haptic  at the start of a tick (before read: a tick's read, evaluate
//           and write all go to one scene) exchanges the offer out (acq_rel);
//           if there is one: next.hand_over_from(current) (the new scene's
//           first mode ramps from the old forces: no step for the hand or
//           the tissue), current = next, then running = id (release): the
//           acknowledgement.
//   main    polls running() (acquire). Once it reads id, every access the
//           haptic thread made to the old generation happened before, and
//           the haptic thread will not touch it again (it only ever reads
//           `current`, which it wrote itself): the old generation may be
//           destroyed. If the loop ended before taking the offer, withdraw()
//           exchanges it back; exactly one of the two exchanges gets it.
// On the haptic thread that is two atomic loads a tick, and at a swap one
// exchange, one copy of the old scene's last state and two stores: no
// allocation, no lock, no exception, bounded.
#pragma once

#include <atomic>
#include <cstdint>

#include "loop/tick.hpp"
#include "scene/teleop_scene.hpp"

namespace vfix {

class SceneSwitch final : public TickHandler {
 public:
  // [main, before the loop] `first` runs from the first tick as generation
  // `first_id`. Scenes must outlive the loop's use of them (see above).
  explicit SceneSwitch(TeleopScene& first, uint64_t first_id = 1) noexcept;

  // [main] Offers `next` (fully built, never ticked: its on_start is not
  // called, hand_over_from takes the old scene's last reads instead) as
  // generation `id`. False while an earlier offer is neither acknowledged
  // (running() == its id) nor withdrawn.
  bool offer(TeleopScene& next, uint64_t id) noexcept;
  // [main] Takes back a pending offer; true if it was still pending (the
  // haptic thread will never see it), false if the haptic thread took it.
  bool withdraw() noexcept;
  // [any] The generation the haptic thread runs now.
  uint64_t running() const noexcept { return running_.load(std::memory_order_acquire); }
  // [main, once running() says which, or after the loop] The scene the
  // haptic thread runs (or ran last).
  TeleopScene& current() const noexcept { return *current_.load(std::memory_order_acquire); }
  // [any] Swaps performed.
  uint64_t swaps() const noexcept { return swaps_.load(std::memory_order_acquire); }

  // [haptic] The TickHandler: on_start is the first scene's; each tick goes
  // to the current one.
  void on_start() override;
  void read(const TickContext& ctx) noexcept override;
  void evaluate(const TickContext& ctx) noexcept override;
  void write(const TickContext& ctx) noexcept override;
  void fail_safe(const TickContext& ctx) noexcept override;

 private:
  // Written by the haptic thread only; atomic so that the main thread may
  // read it after the acknowledgement without a data race.
  std::atomic<TeleopScene*> current_;
  std::atomic<TeleopScene*> pending_{nullptr};
  uint64_t pending_id_ = 0;  // written before pending_'s release store, read after its acquire
  uint64_t offered_ = 0;     // main only: the last offer's id, 0 once it is settled
  std::atomic<uint64_t> running_;
  std::atomic<uint64_t> swaps_{0};
};

}  // namespace vfix
