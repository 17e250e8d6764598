// The memory an engine and its guardian share: one memfd, mapped by both,
// made by the engine (GuardClient) and handed over a UNIX socket
// (SCM_RIGHTS). Every field both sides touch is a lock-free atomic, so the
// haptic thread beats with one store and the guardian reads without ever
// waiting on the engine (docs/devices.md, "The guardian").
//
// Who writes what:
//  - beat_ns: the haptic thread, once per tick (after the tick's writes):
//    CLOCK_MONOTONIC in ns. 0: the loop is not running (before the first
//    tick, after the last one's final zero): only the engine's death is
//    watched then, since the devices were sent zero when the loop ended.
//  - closing: the engine at a normal end (nothing to guard any more).
//  - a slot's datagram: the device plugin (any thread, seqlock below).
//  - trips, a slot's fired/fired_ns: the guardian.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace vfix::guard {

inline constexpr uint64_t kMagic = 0x3144524155474656ull;  // "VFGUARD1"
inline constexpr uint32_t kLayout = 1;
inline constexpr uint32_t kMaxSlots = 8;
inline constexpr std::size_t kMaxDatagram = 1024;  // the sawSocketStreamer's buffer
inline constexpr std::size_t kNameBytes = 32;

static_assert(std::atomic<uint64_t>::is_always_lock_free &&
                  std::atomic<int64_t>::is_always_lock_free &&
                  std::atomic<uint32_t>::is_always_lock_free,
              "the guard block is shared between processes: its atomics must be lock-free");

enum SlotState : uint32_t { kFree = 0, kDisarmed = 1, kArmed = 2 };

// One device link the guardian may command: what it sends (a datagram, to
// an IPv4 address and port, on the device's own socket, whose copy the
// guardian holds) when the engine stops beating for timeout_ns or dies.
struct Slot {
  std::atomic<uint32_t> state{kFree};
  // Seqlock over destination, length and words: odd while a writer is in.
  // Writers take it with a compare-exchange from even (a second writer
  // at the same moment is told "busy" and tries again next time: no one
  // waits), readers copy and check that it did not move.
  std::atomic<uint32_t> version{0};
  std::atomic<uint64_t> destination{0};  // address << 16 | port
  std::atomic<uint32_t> length{0};
  std::atomic<int64_t> timeout_ns{0};
  std::atomic<uint64_t> words[kMaxDatagram / 8]{};
  char name[kNameBytes] = {};  // written before the guardian is told of the slot
  // The guardian's.
  std::atomic<uint64_t> fired{0};     // bursts sent
  std::atomic<int64_t> fired_ns{0};   // CLOCK_MONOTONIC of the last burst's first send
};

struct Block {
  uint64_t magic = kMagic;
  uint32_t layout = kLayout;
  uint32_t slot_count = kMaxSlots;
  std::atomic<int64_t> beat_ns{0};
  std::atomic<uint32_t> closing{0};
  // The guardian's: silences (or a death) it acted on, and the heartbeat
  // the last one followed, so that whoever reads the block can tell the
  // delay from the last heartbeat to the zero on the wire.
  std::atomic<uint64_t> trips{0};
  std::atomic<int64_t> trip_beat_ns{0};
  std::atomic<int64_t> trip_ns{0};
  Slot slots[kMaxSlots];
};

// [any thread, real-time safe] Write a slot's datagram. False: another
// writer is in (busy), or the arguments do not fit.
bool write_slot(Slot& s, uint32_t address, uint16_t port, const void* data,
                std::size_t length) noexcept;
// [any thread, real-time safe] A consistent copy; false when a writer was in
// every one of the few tries (the caller tries again on its next pass).
bool read_slot(const Slot& s, uint32_t& address, uint16_t& port, unsigned char* data,
               std::size_t& length) noexcept;

// CLOCK_MONOTONIC in ns (steady_clock on Linux is the same clock, so the
// engine's and the guardian's times compare).
int64_t monotonic_ns() noexcept;

}  // namespace vfix::guard
