// A bounded multi-producer queue of fixed-size log lines (Dmitry Vyukov's
// bounded MPMC ring): plugins on any thread, the haptic one included, push;
// the main thread drains. Pushing never allocates, locks or blocks: a line
// that does not fit is dropped and counted.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string_view>

namespace vfix::plugin {

class LogQueue {
 public:
  // The ABI promises 255 bytes of text per line (vfix_host.log).
  static constexpr std::size_t kMaxText = 255;

  // [main-thread] `capacity` is rounded up to a power of two (at least 2).
  explicit LogQueue(std::size_t capacity = 1024);
  LogQueue(const LogQueue&) = delete;
  LogQueue& operator=(const LogQueue&) = delete;

  // [thread-safe, real-time safe] Copies at most kMaxText bytes of `text`
  // (cut at a UTF-8 character boundary). False when the queue was full.
  bool push(int32_t level, std::string_view text) noexcept;
  // As above for a C string, read no further than kMaxText bytes.
  bool push(int32_t level, const char* text) noexcept;

  // [main-thread] Hands each queued line to `sink`, oldest first, at most
  // capacity() of them (so that busy producers cannot keep it here), then one
  // warning line if lines were dropped since the last drain. Returns the
  // number of queued lines handed over (not counting that warning).
  std::size_t drain(const std::function<void(int32_t level, std::string_view text)>& sink);

  // [thread-safe] Lines dropped because the queue was full, since creation.
  uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  std::size_t capacity() const noexcept { return mask_ + 1; }

 private:
  struct Slot {
    // Vyukov's turn counter: == position when free for the producer of that
    // position, == position + 1 once written and ready for the consumer.
    std::atomic<std::size_t> sequence;
    int32_t level;
    uint32_t length;
    char text[kMaxText];
  };

  std::unique_ptr<Slot[]> slots_;
  std::size_t mask_;
  // Apart, so that producers and the consumer do not share a cache line.
  alignas(64) std::atomic<std::size_t> enqueue_{0};
  alignas(64) std::atomic<std::size_t> dequeue_{0};
  alignas(64) std::atomic<uint64_t> dropped_{0};
  uint64_t reported_dropped_ = 0;  // main thread only
};

}  // namespace vfix::plugin
