#include "scene/telemetry.hpp"

namespace vfix {

void Telemetry::publish(const TelemetrySample& sample) noexcept {
  slots_[back_] = sample;
  // acq_rel: the reader that takes this slot sees the writes above, and the
  // slot handed back to us is one the reader has finished with.
  back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & ~kFresh;

  const uint32_t m_pressed = sample.master_buttons & ~prev_master_buttons_;
  const uint32_t s_pressed = sample.slave_buttons & ~prev_slave_buttons_;
  prev_master_buttons_ = sample.master_buttons;
  prev_slave_buttons_ = sample.slave_buttons;
  if (m_pressed != 0) master_presses_.fetch_or(m_pressed, std::memory_order_acq_rel);
  if (s_pressed != 0) slave_presses_.fetch_or(s_pressed, std::memory_order_acq_rel);
}

bool Telemetry::latest(TelemetrySample& out) noexcept {
  if ((middle_.load(std::memory_order_acquire) & kFresh) != 0) {
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & ~kFresh;
    any_ = true;
  }
  if (!any_) return false;
  out = slots_[front_];
  return true;
}

}  // namespace vfix
