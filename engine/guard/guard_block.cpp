#include "guard/guard_block.hpp"

#include <cstring>
#include <ctime>

namespace vfix::guard {

bool write_slot(Slot& s, uint32_t address, uint16_t port, const void* data,
                std::size_t length) noexcept {
  if (length > kMaxDatagram || (length > 0 && data == nullptr)) return false;
  uint32_t v = s.version.load(std::memory_order_relaxed);
  if ((v & 1u) != 0 ||
      !s.version.compare_exchange_strong(v, v + 1, std::memory_order_acquire,
                                         std::memory_order_relaxed))
    return false;
  // No fences (TSan does not model them): the fields are stored with
  // release and loaded with acquire, so a reader that sees any new field
  // also sees the odd version, and its second version load cannot pass
  // its field loads.
  s.destination.store((static_cast<uint64_t>(address) << 16) | port, std::memory_order_release);
  s.length.store(static_cast<uint32_t>(length), std::memory_order_release);
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t w = 0; w * 8 < length; ++w) {
    uint64_t word = 0;
    const std::size_t n = length - w * 8 < 8 ? length - w * 8 : 8;
    std::memcpy(&word, bytes + w * 8, n);
    s.words[w].store(word, std::memory_order_release);
  }
  s.version.store(v + 2, std::memory_order_release);
  return true;
}

bool read_slot(const Slot& s, uint32_t& address, uint16_t& port, unsigned char* data,
               std::size_t& length) noexcept {
  for (int attempt = 0; attempt < 64; ++attempt) {
    const uint32_t v0 = s.version.load(std::memory_order_acquire);
    if ((v0 & 1u) != 0) continue;
    const uint64_t d = s.destination.load(std::memory_order_acquire);
    std::size_t n = s.length.load(std::memory_order_acquire);
    if (n > kMaxDatagram) n = kMaxDatagram;
    for (std::size_t w = 0; w * 8 < n; ++w) {
      const uint64_t word = s.words[w].load(std::memory_order_acquire);
      std::memcpy(data + w * 8, &word, n - w * 8 < 8 ? n - w * 8 : 8);
    }
    if (s.version.load(std::memory_order_relaxed) != v0) continue;
    address = static_cast<uint32_t>(d >> 16);
    port = static_cast<uint16_t>(d & 0xffffu);
    length = n;
    return true;
  }
  return false;
}

int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace vfix::guard
