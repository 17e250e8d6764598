#include "plugin/log_queue.hpp"

#include "plugin/text.hpp"

#include <vfix/abi.h>

#include <cstring>
#include <string>

namespace vfix::plugin {
namespace {

std::size_t round_up_pow2(std::size_t n) {
  std::size_t p = 2;
  while (p < n) p <<= 1;
  return p;
}

// The longest prefix of at most `max` bytes that does not cut a UTF-8
// sequence: back off over continuation bytes (10xxxxxx).
std::size_t utf8_cut(std::string_view s, std::size_t max) {
  if (s.size() <= max) return s.size();
  std::size_t n = max;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return n;
}

static_assert(std::atomic<std::size_t>::is_always_lock_free);
static_assert(std::atomic<uint64_t>::is_always_lock_free);

}  // namespace

LogQueue::LogQueue(std::size_t capacity)
    : slots_(new Slot[round_up_pow2(capacity)]), mask_(round_up_pow2(capacity) - 1) {
  for (std::size_t i = 0; i <= mask_; ++i) slots_[i].sequence.store(i, std::memory_order_relaxed);
}

bool LogQueue::push(int32_t level, const char* text) noexcept {
  if (text == nullptr) return push(level, std::string_view("(null)"));
  // strnlen: a plugin's unterminated buffer must not be read past the limit.
  return push(level, std::string_view(text, strnlen(text, kMaxText + 1)));
}

bool LogQueue::push(int32_t level, std::string_view text) noexcept {
  std::size_t pos = enqueue_.load(std::memory_order_relaxed);
  Slot* slot = nullptr;
  for (;;) {
    slot = &slots_[pos & mask_];
    const std::size_t seq = slot->sequence.load(std::memory_order_acquire);
    const auto diff = static_cast<std::ptrdiff_t>(seq - pos);
    if (diff == 0) {
      if (enqueue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
    } else if (diff < 0) {
      dropped_.fetch_add(1, std::memory_order_relaxed);  // full: the consumer is a lap behind
      return false;
    } else {
      pos = enqueue_.load(std::memory_order_relaxed);  // another producer took it
    }
  }
  const std::size_t n = utf8_cut(text, kMaxText);
  slot->level = level;
  slot->length = static_cast<uint32_t>(n);
  std::memcpy(slot->text, text.data(), n);
  slot->sequence.store(pos + 1, std::memory_order_release);
  return true;
}

std::size_t LogQueue::drain(const std::function<void(int32_t, std::string_view)>& sink) {
  std::size_t delivered = 0;
  while (delivered <= mask_) {
    std::size_t pos = dequeue_.load(std::memory_order_relaxed);
    Slot* slot = nullptr;
    for (;;) {
      slot = &slots_[pos & mask_];
      const std::size_t seq = slot->sequence.load(std::memory_order_acquire);
      const auto diff = static_cast<std::ptrdiff_t>(seq - (pos + 1));
      if (diff == 0) {
        if (dequeue_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) break;
      } else if (diff < 0) {
        slot = nullptr;  // empty, or the next line is still being written
        break;
      } else {
        pos = dequeue_.load(std::memory_order_relaxed);
      }
    }
    if (slot == nullptr) break;
    // Copy out and free the slot before calling the sink, so that a slow
    // sink does not hold the producers up.
    const int32_t level = slot->level;
    const std::size_t length = slot->length;
    char text[kMaxText];
    std::memcpy(text, slot->text, length);
    slot->sequence.store(pos + mask_ + 1, std::memory_order_release);
    sink(level, std::string_view(text, length));
    ++delivered;
  }
  const uint64_t dropped = dropped_.load(std::memory_order_relaxed);
  if (dropped != reported_dropped_) {
    const std::string line = cat(std::to_string(dropped - reported_dropped_),
                                 " log lines dropped: the log queue was full");
    reported_dropped_ = dropped;
    sink(VFIX_LOG_WARN, line);
  }
  return delivered;
}

}  // namespace vfix::plugin
