#include "scene/scene_switch.hpp"

namespace vfix {

SceneSwitch::SceneSwitch(TeleopScene& first, uint64_t first_id) noexcept
    : current_(&first), running_(first_id) {}

bool SceneSwitch::offer(TeleopScene& next, uint64_t id) noexcept {
  // Until the previous offer is settled the haptic thread may still be
  // about to read pending_id_: writing it now would race.
  if (offered_ != 0 && running() != offered_) return false;
  offered_ = id;
  pending_id_ = id;
  pending_.store(&next, std::memory_order_release);
  return true;
}

bool SceneSwitch::withdraw() noexcept {
  const bool withdrawn = pending_.exchange(nullptr, std::memory_order_acq_rel) != nullptr;
  if (withdrawn) offered_ = 0;
  return withdrawn;
}

void SceneSwitch::on_start() { current_.load(std::memory_order_relaxed)->on_start(); }

void SceneSwitch::read(const TickContext& ctx) noexcept {
  // A load first: the common tick (nothing offered) does not write the
  // shared line.
  if (pending_.load(std::memory_order_relaxed) != nullptr) {
    if (TeleopScene* next = pending_.exchange(nullptr, std::memory_order_acq_rel)) {
      TeleopScene* old = current_.load(std::memory_order_relaxed);
      next->hand_over_from(*old);
      current_.store(next, std::memory_order_release);
      swaps_.fetch_add(1, std::memory_order_relaxed);
      running_.store(pending_id_, std::memory_order_release);  // the acknowledgement
    }
  }
  current_.load(std::memory_order_relaxed)->read(ctx);
}

void SceneSwitch::evaluate(const TickContext& ctx) noexcept {
  current_.load(std::memory_order_relaxed)->evaluate(ctx);
}

void SceneSwitch::write(const TickContext& ctx) noexcept {
  current_.load(std::memory_order_relaxed)->write(ctx);
}

void SceneSwitch::fail_safe(const TickContext& ctx) noexcept {
  current_.load(std::memory_order_relaxed)->fail_safe(ctx);
}

}  // namespace vfix
