// Link 1 of the dvrk_mtm plugin: the sawSocketStreamer's UDP JSON. It owns
// the socket and the arm's last known state, and sends servo_ci (only: a
// stock streamer cannot carry state_command) to the streamer's address (the streamer sends from an
// ephemeral port and reads on it, so vfix replies to where it heard from).
//
// Pinning. The link belongs to one streamer, address and port: the
// configured one (`host_port`), or else the sender of the session's first
// valid measured_cp. From then on it never follows another sender: a
// datagram from any other port of the host is refused as a foreign sender
// unless it carries pedal events only (the console's pedal streamers send
// from ports of their own; parameter pedal_streamers), and nothing is ever
// sent to such a sender. A second sender of arm state (measured_cp,
// measured_cv, operating_state) is a second streamer: refused, counted,
// and told once in the log with both endpoints. Silence does not unpin:
// only open() (configure, after a cleanup or a recovery) learns afresh.
//
// Timestamps. A measured_cp is taken when its Timestamp is after the last
// taken (a repeat or an older one is refused as a stale sequence; after a
// silence, accept_any_timestamp, any older one is taken: the console may
// have restarted). One whose Timestamp leads this machine's clock by more
// than max_timestamp_jump beyond the most any taken one led it is refused
// (kValue): a far-future Timestamp (1e9, 1e308) cannot lock the streamer
// out. And when kRebaseAfter refused ones in a row agree among themselves
// (each after the one before, by no more than the time between them plus
// the bound), the one taken before them was the outlier: the newest is
// taken and the clock followed from there, so an implausible sample that
// got in holds the stream back for a few samples at most.
//
// Threads. The haptic thread (read/write), the main thread (configure,
// activate, deactivate, destroy) and the plugin's no-write watchdog all use
// the link:
//  - receiving and the state it updates belong to whoever holds the
//    receive token (an atomic); the haptic thread only ever tries to take
//    it and, when the main thread holds it, reports its last state instead
//    of waiting;
//  - sending is send_to() on a socket that stays open until destruction,
//    to an address kept in an atomic, with atomic counters: any thread.
// A second link (a force stream over ROS or OpenIGTLink) would sit beside
// this one; the plugin asks each for what it can carry.
#pragma once

#include "devio/cartesian_impedance.hpp"
#include "devio/streamer_json.hpp"
#include "devio/udp_link.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

namespace vfix::dvrk {

// The arm as the streamer last reported it.
struct ArmState {
  bool has_cp = false, has_cv = false, has_operating_state = false;
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double p[3] = {0, 0, 0};
  double v[3] = {0, 0, 0}, w[3] = {0, 0, 0};
  devio::OperatingStateMessage operating_state;
  uint32_t buttons = 0;
  uint64_t cp_count = 0;  // valid measured_cp taken so far
  // {"Button":...} events received: a stock streamer's carry no press or
  // release (cisst's prmEventButton has no JSON), so they change no bit.
  uint64_t generic_buttons = 0;
};

struct StreamerLinkOptions {
  devio::Endpoint listen{};
  bool allow_network = false;
  uint32_t streamer_address = 0x7f000001u;
  // The streamer's own port when known (a streamer, or an emulator, bound
  // to a fixed port); 0: learnt from the first valid measured_cp.
  uint16_t streamer_port = 0;
  // Pedal events (datagrams with button events only) are taken from other
  // ports of the streamer's host too: the console's pedal streamers.
  bool pedal_streamers = true;
  // s: how far a measured_cp's Timestamp may lead this machine's clock
  // beyond the most a taken one led it.
  double max_timestamp_jump = 1.0;
};

class StreamerLink {
 public:
  // Refused ones in a row that agree among themselves, after which the
  // newest of them is taken (see above).
  static constexpr uint32_t kRebaseAfter = 3;

  // [main] Bind o.listen, pin to o.streamer_port if given; forget the
  // session before (pin, Timestamps, second streamer).
  bool open(const StreamerLinkOptions& o, std::string& error);
  void close() noexcept { link_.close(); }
  devio::Endpoint local() const noexcept { return link_.local(); }

  // The receive token. try_take never waits (haptic); take spins with
  // short sleeps (main, bounded by the caller's timeout).
  bool try_take() noexcept;
  void take() noexcept;
  void give() noexcept;

  // [token holder] Drain at most max_datagrams; returns how many valid
  // measured_cp were taken. Every refusal is counted by reason; the first
  // of each reason is described in a note (for the log).
  uint32_t drain(uint32_t max_datagrams) noexcept;
  const ArmState& state() const noexcept { return state_; }
  // [token holder] The next measured_cp is taken whatever its Timestamp
  // (after a silence: the console may have restarted its clock), unless it
  // leads the clock implausibly.
  void accept_any_timestamp() noexcept { accept_any_stamp_ = true; }

  // [token holder] The streamer the link is pinned to (valid when pinned()),
  // and a second streamer heard since open() (valid when
  // second_streamer_heard()).
  bool pinned() const noexcept { return pinned_; }
  devio::Endpoint pin() const noexcept { return pin_; }
  bool second_streamer_heard() const noexcept { return second_heard_; }
  devio::Endpoint second_streamer() const noexcept { return second_; }

  // [any thread] The streamer's address is known (it has spoken).
  bool has_destination() const noexcept { return dest_.load(std::memory_order_acquire) != 0; }
  // [any thread] Send one datagram to the streamer.
  bool send(const char* data, std::size_t n) noexcept;
  // [any thread] The zero impedance, prebuilt.
  bool send_zero() noexcept { return send(zero_, zero_len_); }
  const char* zero_datagram() const noexcept { return zero_; }
  std::size_t zero_length() const noexcept { return zero_len_; }
  // [any thread] Where commands go (false while the streamer has not spoken).
  bool destination(devio::Endpoint& out) const noexcept {
    const uint64_t d = dest_.load(std::memory_order_acquire);
    if (d == 0) return false;
    out = devio::Endpoint{static_cast<uint32_t>((d - 1) >> 16), static_cast<uint16_t>((d - 1) & 0xffffu)};
    return true;
  }
  // The socket, for the guardian's copy (-1 when closed).
  int fd() const noexcept { return link_.fd(); }

  devio::LinkCounters& counters() noexcept { return link_.counters(); }
  const devio::LinkCounters& counters() const noexcept { return link_.counters(); }

  // A note for the log (a refusal reason's first occurrence, a second
  // streamer, a foreign address, a rebase), or false (main thread after
  // drain, or the haptic thread: written once per kind, then read).
  bool take_new_reject_note(char* out, std::size_t size) noexcept;

 private:
  // The kinds of note, each logged once per session; below them, the
  // refusal reasons (devio::Reject) by their value.
  static constexpr uint32_t kNoteSecondStreamer = 1u << 20;
  static constexpr uint32_t kNoteForeignAddress = 1u << 21;
  static constexpr uint32_t kNoteRebase = 1u << 22;
  static constexpr uint32_t kNoteGenericButton = 1u << 23;

  void process(const char* data, std::size_t n, const devio::Endpoint& from, double now) noexcept;
  // The measured_cp's Timestamp judged; false with the refusal in `e`.
  bool judge_stamp(double stamp, double now, devio::ParseError& e) noexcept;
  void take_stamp(double stamp, double lead, bool rebase) noexcept;
  void refuse(const devio::ParseError& e) noexcept;
  void refuse_foreign(const devio::Endpoint& from, bool arm_state) noexcept;
  void apply(const devio::StreamerMessage& m, bool arm_state) noexcept;
  bool begin_note(uint32_t kind) noexcept;
  void end_note() noexcept { note_ready_.store(true, std::memory_order_release); }
  void note_reject(const devio::ParseError& e) noexcept;

  devio::UdpLink link_;
  std::atomic<int> owner_{0};          // 0 free, 1 taken
  std::atomic<uint64_t> dest_{0};      // (address << 16 | port) + 1, 0 = unknown
  StreamerLinkOptions o_{};
  // Token holder only from here.
  ArmState state_;
  bool pinned_ = false;
  devio::Endpoint pin_{};
  bool second_heard_ = false;
  devio::Endpoint second_{};
  char zero_[devio::kMaxDatagram + 1] = {};
  std::size_t zero_len_ = 0;
  // First occurrence of each note kind, for one log line each.
  uint32_t noted_ = 0;
  char note_[256] = {};
  std::atomic<bool> note_ready_{false};
  uint32_t taken_cp_ = 0;
  // The newest measured_cp's Timestamp taken, the most a taken one led
  // this machine's steady clock by (s), and the run of refused ones.
  double last_cp_stamp_ = 0.0;
  double max_lead_ = 0.0;
  bool have_cp_stamp_ = false;
  bool accept_any_stamp_ = false;
  uint32_t run_ = 0;
  double run_stamp_ = 0.0, run_now_ = 0.0;
};

}  // namespace vfix::dvrk
