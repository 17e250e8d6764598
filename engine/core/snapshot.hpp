// Publication of immutable snapshots (a Model, a SceneSpec...) from a writer
// thread to a few real-time readers, with deferred reclamation: the writer
// swaps in a new snapshot between two ticks and frees an old one only once no
// reader can still be looking at it (hazard-pointer style, one slot per
// registered reader).
//
// Threads:
//   [main-thread]   construction, reader(), destruction (no reader active).
//   [writer-thread] publish(), reclaim(), retired_count(); one writer at a
//                   time (they share the unsynchronised retired list).
//   [reader]        Reader::acquire()/release(), each Reader on one thread.
//                   No allocation, never waits for the writer, and bounded:
//                   at most kValidateAttempts validation rounds, then a
//                   wait-free fallback.
//
// Protocol. Each reader owns a hazard slot. acquire() first tries the
// classic hazard-pointer round, up to kValidateAttempts times:
//     V1  p = current        (seq_cst)
//     V2  slot = p           (seq_cst)
//     V3  current == p ?     (seq_cst)  yes: p is protected, return it
// and only if the writer kept publishing in between every time (it would
// have to publish faster than three loads and a store), announces instead:
//     F1  slot = PENDING     (seq_cst)
//     F2  p = current        (seq_cst)
//     F3  slot = p           (release)
// The writer retires, then scans:
//     W1  old = current.exchange(new)   (seq_cst)
//     W2  s = slot                      (seq_cst), for each slot
//     W3  free a retired snapshot unless some s equals it; if some s is
//         PENDING (after a few re-reads) free nothing this time.
// release() is R4: slot = EMPTY (release).
//
// Why it is safe. V2;V3, F1;F2 and W1;W2 are each a store followed by a load
// of another location (the Dekker pattern). Acquire/release cannot order a
// store before a later load (x86 store buffers reorder exactly that), so
// these six are seq_cst: then there is one total order S of them.
//   Validated path: if W2 does not see p (reads a value older than V2), W2
//   precedes V2 in S, so W1 precedes V3, and V3 reads `new` or later, not
//   p: validation fails and the reader retries. So a validated p was either
//   still current at W1 (not retired by it) or seen in the slot by W2.
//   Fallback path: if W2 reads a value older than F1, W2 precedes F1 in S,
//   so W1 precedes F2, and F2 returns `new` or later, never a snapshot
//   retired at or before W1. If W2 reads PENDING, nothing is freed. If it
//   reads p (F3), p is kept.
// W2 is an acquire load; reading EMPTY written by R4 (release) makes the
// reader's reads of *p happen before the writer's delete. W1 releases the
// new snapshot's construction and V1/V3/F2 acquire it.
//
// Memory bound. Without fallbacks, after any reclaim() at most one retired
// snapshot per reader survives (the one its slot names). A fallback can
// defer reclamation until the reader leaves PENDING (a few instructions,
// unless it is preempted right there); Reader::fallbacks() counts them.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/check.hpp"

namespace vfix {

template <class T>
class SnapshotCell {
  using Word = std::uintptr_t;
  static constexpr Word kEmpty = 0;
  // No object lives at address 1, so it cannot be confused with a snapshot.
  static constexpr Word kPending = 1;
  static constexpr int kPendingRereads = 256;
  static constexpr int kValidateAttempts = 16;

  struct alignas(64) Slot {  // one line per reader: no false sharing
    std::atomic<Word> hazard{kEmpty};
    std::atomic<bool> registered{false};
  };

 public:
  class Reader;

  // Holds the reader's snapshot for a scope; release on destruction.
  class Guard {
   public:
    explicit Guard(Reader& r) noexcept : reader_(&r), p_(r.acquire()) {}
    ~Guard() { reader_->release(); }
    Guard(const Guard&) = delete;
    Guard& operator=(const Guard&) = delete;
    const T* get() const noexcept { return p_; }
    const T& operator*() const noexcept { return *p_; }
    const T* operator->() const noexcept { return p_; }

   private:
    Reader* reader_;
    const T* p_;
  };

  class Reader {
   public:
    Reader() = default;
    Reader(Reader&& o) noexcept
        : cell_(o.cell_), slot_(std::exchange(o.slot_, nullptr)), fallbacks_(o.fallbacks_) {}
    Reader& operator=(Reader&& o) noexcept {
      if (this != &o) {
        unregister();
        cell_ = o.cell_;
        slot_ = std::exchange(o.slot_, nullptr);
        fallbacks_ = o.fallbacks_;
      }
      return *this;
    }
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;
    ~Reader() { unregister(); }

    // [reader] The current snapshot, valid until release() or the next
    // acquire() of this reader, whatever the writer publishes meanwhile. A
    // reader holds at most one snapshot: acquiring again drops the previous.
    // Never null, except on a haptic thread after the invariant below
    // failed (an unregistered reader: moved from, or default-constructed);
    // the loop then stops after the tick (core/check.hpp), and the caller's
    // null path only has to get it there.
    const T* acquire() noexcept {
      if (!VFIX_DEMAND(slot_ != nullptr,
                       "acquire() on a SnapshotCell reader that holds no slot (moved from, or "
                       "never given one by SnapshotCell::reader())"))
        return nullptr;
      const std::atomic<const T*>& current = cell_->current_;
      for (int attempt = 0; attempt < kValidateAttempts; ++attempt) {
        const T* p = current.load(std::memory_order_seq_cst);                    // V1
        slot_->hazard.store(reinterpret_cast<Word>(p), std::memory_order_seq_cst);  // V2
        if (current.load(std::memory_order_seq_cst) == p) return p;              // V3
      }
      ++fallbacks_;
      slot_->hazard.store(kPending, std::memory_order_seq_cst);                  // F1
      const T* p = current.load(std::memory_order_seq_cst);                      // F2
      slot_->hazard.store(reinterpret_cast<Word>(p), std::memory_order_release);  // F3
      return p;
    }

    // [reader] Ends the use of the acquired snapshot.
    void release() noexcept {
      if (!VFIX_DEMAND(slot_ != nullptr, "release() on a SnapshotCell reader that holds no slot"))
        return;
      slot_->hazard.store(kEmpty, std::memory_order_release);  // R4
    }

    // RAII form of acquire/release.
    Guard guard() noexcept { return Guard(*this); }

    bool valid() const noexcept { return slot_ != nullptr; }

    // Acquires that fell back to the wait-free announce (normally 0).
    uint64_t fallbacks() const noexcept { return fallbacks_; }

   private:
    friend class SnapshotCell;
    Reader(SnapshotCell* cell, Slot* slot) noexcept : cell_(cell), slot_(slot) {}
    void unregister() noexcept {
      if (slot_ == nullptr) return;
      slot_->hazard.store(kEmpty, std::memory_order_release);
      slot_->registered.store(false, std::memory_order_release);
      slot_ = nullptr;
    }
    SnapshotCell* cell_ = nullptr;
    Slot* slot_ = nullptr;
    uint64_t fallbacks_ = 0;
  };

  // [main-thread] Starts with `initial` (required: readers never see null).
  explicit SnapshotCell(std::unique_ptr<const T> initial, unsigned max_readers = 4)
      : slot_count_(max_readers), slots_(std::make_unique<Slot[]>(max_readers)) {
    if (!initial) throw std::invalid_argument("SnapshotCell needs an initial snapshot");
    if (max_readers == 0) throw std::invalid_argument("SnapshotCell needs at least one reader slot");
    held_.reserve(max_readers);  // reclaim() then never allocates
    current_.store(initial.release(), std::memory_order_relaxed);
  }

  SnapshotCell(const SnapshotCell&) = delete;
  SnapshotCell& operator=(const SnapshotCell&) = delete;

  // [main-thread] Every Reader must be gone or idle: nothing is held.
  ~SnapshotCell() {
    for (const T* p : retired_) delete p;
    delete current_.load(std::memory_order_relaxed);
  }

  // [main-thread] Claims a free reader slot; throws std::length_error when
  // all max_readers slots are taken. Do this before the readers' loops start.
  Reader reader() {
    for (unsigned i = 0; i < slot_count_; ++i) {
      bool expected = false;
      if (slots_[i].registered.compare_exchange_strong(expected, true, std::memory_order_acq_rel))
        return Reader(this, &slots_[i]);
    }
    throw std::length_error("SnapshotCell: all " + std::to_string(slot_count_) +
                            " reader slots are in use");
  }

  // [writer-thread] Makes `next` current. Never waits for readers: the
  // previous snapshot is retired, then whatever is reclaimable is freed.
  void publish(std::unique_ptr<const T> next) {
    if (!next) throw std::invalid_argument("SnapshotCell::publish: null snapshot");
    retired_.reserve(retired_.size() + 1);  // so that nothing below can throw
    const T* old = current_.exchange(next.release(), std::memory_order_seq_cst);  // W1
    retired_.push_back(old);
    reclaim();
  }

  // [writer-thread] Frees every retired snapshot that no reader holds and
  // returns how many were freed. A reader caught in its fallback (between F1
  // and F3) may hold anything: then nothing is freed this time, and a later
  // call will.
  std::size_t reclaim() noexcept {
    if (retired_.empty()) return 0;
    held_.clear();
    for (unsigned i = 0; i < slot_count_; ++i) {
      // Any seq_cst read after W1 is a valid W2, so a slot seen PENDING may
      // be read again: a reader leaves PENDING within a few instructions.
      // Bounded, so a descheduled reader costs the writer a little time and
      // a deferred free, never a wait.
      Word w = slots_[i].hazard.load(std::memory_order_seq_cst);  // W2
      for (int retry = 0; w == kPending && retry < kPendingRereads; ++retry)
        w = slots_[i].hazard.load(std::memory_order_seq_cst);
      if (w == kPending) return 0;
      if (w != kEmpty) held_.push_back(w);
    }
    std::size_t freed = 0;
    std::size_t kept = 0;
    for (const T* p : retired_) {
      bool in_use = false;
      for (Word w : held_) in_use = in_use || w == reinterpret_cast<Word>(p);
      if (in_use) {
        retired_[kept++] = p;
      } else {
        delete p;  // W3
        ++freed;
      }
    }
    retired_.resize(kept);
    return freed;
  }

  // [writer-thread] Retired snapshots not yet freed.
  std::size_t retired_count() const noexcept { return retired_.size(); }

  // [writer-thread] The snapshot readers now get; only the writer may use
  // it without a Reader, since only the writer frees.
  const T* writer_current() const noexcept { return current_.load(std::memory_order_relaxed); }

  unsigned max_readers() const noexcept { return slot_count_; }

 private:
  std::atomic<const T*> current_{nullptr};
  const unsigned slot_count_;
  const std::unique_ptr<Slot[]> slots_;
  std::vector<const T*> retired_;  // writer-thread only
  std::vector<Word> held_;         // writer-thread scratch for reclaim()
};

}  // namespace vfix
