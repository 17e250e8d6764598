// A bounded lock-free queue between exactly one producer thread and exactly
// one consumer thread (e.g. haptic thread -> recorder). Wait-free on both
// sides: each operation is a few loads and one store, never a retry loop.
#pragma once

#include <atomic>
#include <bit>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace vfix {

template <class T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>,
                "SpscRing<T> copies slots with plain assignment from two threads; "
                "T must be trivially copyable");
  static_assert(std::is_default_constructible_v<T>, "slots are preallocated");

 public:
  // [main-thread] Capacity is rounded up to a power of two so that the slot
  // index is a mask; this is the only allocation the ring ever makes.
  explicit SpscRing(std::size_t min_capacity)
      : capacity_(round_capacity(min_capacity)), mask_(capacity_ - 1),
        slots_(std::make_unique<T[]>(capacity_)) {}

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // [producer] False when the ring is full; the item is then not queued.
  bool try_push(const T& item) noexcept {
    const std::size_t tail = prod_.tail.load(std::memory_order_relaxed);
    if (tail - prod_.cached_head == capacity_) {
      // Looked full with a stale view: refresh it once. Acquire pairs with the
      // consumer's release of head, so the slot it freed is really free.
      prod_.cached_head = cons_.head.load(std::memory_order_acquire);
      if (tail - prod_.cached_head == capacity_) return false;
    }
    slots_[tail & mask_] = item;
    // Release publishes the slot's contents before the new tail.
    prod_.tail.store(tail + 1, std::memory_order_release);
    return true;
  }

  // [consumer] False when the ring is empty; `out` is then untouched.
  bool try_pop(T& out) noexcept {
    const std::size_t head = cons_.head.load(std::memory_order_relaxed);
    if (head == cons_.cached_tail) {
      cons_.cached_tail = prod_.tail.load(std::memory_order_acquire);
      if (head == cons_.cached_tail) return false;
    }
    out = slots_[head & mask_];
    // Release: the producer may reuse the slot only after our read of it.
    cons_.head.store(head + 1, std::memory_order_release);
    return true;
  }

  // [any] A snapshot that may be stale by the time it is used; exact only
  // when both sides are quiet.
  std::size_t size_approx() const noexcept {
    const std::size_t head = cons_.head.load(std::memory_order_acquire);
    const std::size_t tail = prod_.tail.load(std::memory_order_acquire);
    // Loaded in this order the difference is never negative: tail only grows
    // and was read after head, which can never pass tail.
    const std::size_t n = tail - head;
    return n > capacity_ ? capacity_ : n;
  }

  std::size_t capacity() const noexcept { return capacity_; }

 private:
  // 64 bytes is the line on every x86-64 and most ARM cores; a constant keeps
  // the layout identical across compilers (std::hardware_destructive_
  // interference_size differs between g++ and clang and g++ warns on it).
  static constexpr std::size_t kLine = 64;

  static std::size_t round_capacity(std::size_t n) {
    if (n == 0) throw std::invalid_argument("SpscRing capacity must be at least 1");
    if (n > (std::size_t{1} << (sizeof(std::size_t) * 8 - 2)))
      throw std::invalid_argument("SpscRing capacity too large");
    return std::bit_ceil(n);
  }

  // Indices grow without bound and wrap modulo 2^64; slot = index & mask.
  // Each side owns one line: its own index plus its cached copy of the other
  // side's index, so the common case touches no line the other side writes.
  struct alignas(kLine) Producer {
    std::atomic<std::size_t> tail{0};
    std::size_t cached_head = 0;
  };
  struct alignas(kLine) Consumer {
    std::atomic<std::size_t> head{0};
    std::size_t cached_tail = 0;
  };

  const std::size_t capacity_;
  const std::size_t mask_;
  const std::unique_ptr<T[]> slots_;
  Producer prod_;
  Consumer cons_;
};

}  // namespace vfix
