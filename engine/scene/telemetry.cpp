#include "scene/telemetry.hpp"

namespace vfix {

// The hazard protocol's loads and stores are seq_cst: the writer's store of
// latest_ and its later loads of the hazards, and a reader's store of its
// hazard and its later load of latest_, are in one total order, so either
// the reader sees the newer latest_ (and tries again) or the writer sees the
// hazard (and leaves that slot alone).

TelemetrySample& Telemetry::begin_publish() noexcept {
  uint32_t busy = 0;
  const uint32_t last = latest_.load(std::memory_order_relaxed);  // our own store
  if (last != kNone) busy |= 1u << last;
  for (uint32_t r = 0; r < kReaders; ++r) {
    const uint32_t h = hazard_[r].load(std::memory_order_seq_cst);
    if (h != kNone) busy |= 1u << h;
  }
  // kReaders hazards and the latest leave at least one of kSlots free.
  uint32_t w = 0;
  while ((busy & (1u << w)) != 0) ++w;
  writing_ = w;
  return slots_[w];
}

void Telemetry::commit_publish() noexcept {
  const TelemetrySample& sample = slots_[writing_];
  const uint32_t m_pressed = sample.master_buttons & ~prev_master_buttons_;
  const uint32_t s_pressed = sample.slave_buttons & ~prev_slave_buttons_;
  prev_master_buttons_ = sample.master_buttons;
  prev_slave_buttons_ = sample.slave_buttons;
  latest_.store(writing_, std::memory_order_seq_cst);
  published_.fetch_add(1, std::memory_order_relaxed);
  if (m_pressed != 0) master_presses_.fetch_or(m_pressed, std::memory_order_acq_rel);
  if (s_pressed != 0) slave_presses_.fetch_or(s_pressed, std::memory_order_acq_rel);
}

void Telemetry::publish(const TelemetrySample& sample) noexcept {
  begin_publish() = sample;
  commit_publish();
}

bool Telemetry::latest(TelemetrySample& out, uint32_t reader) noexcept {
  if (reader >= kReaders) return false;
  std::atomic<uint32_t>& hazard = hazard_[reader];
  uint32_t l = latest_.load(std::memory_order_seq_cst);
  for (;;) {
    if (l == kNone) return false;
    hazard.store(l, std::memory_order_seq_cst);
    const uint32_t again = latest_.load(std::memory_order_seq_cst);
    if (again == l) break;
    l = again;
  }
  out = slots_[l];
  // release: the copy above happens before the writer reuses the slot.
  hazard.store(kNone, std::memory_order_release);
  return true;
}

}  // namespace vfix
