// Link 1 of the dvrk_mtm plugin: the sawSocketStreamer's UDP JSON. It owns
// the socket and the arm's last known state, and sends servo_ci and
// state_command to the streamer's address (the streamer sends from an
// ephemeral port and reads on it, so vfix replies to where it heard from).
//
// Threads. The haptic thread (read/write), the main thread (configure,
// activate, deactivate, destroy) and the plugin's no-write watchdog all use
// the link (replies go to the sender of the last measured_cp: the arm's
// streamer, not one forwarding pedals from the same host):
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
};

class StreamerLink {
 public:
  // [main] Bind listen, accept only `streamer` (any port of it).
  // generic_button_bit: the VFIX_BUTTON_* bit a "Button" event sets, or 0.
  bool open(const devio::Endpoint& listen, bool allow_network, uint32_t streamer_address,
            uint32_t generic_button_bit, std::string& error);
  void close() noexcept { link_.close(); }
  devio::Endpoint local() const noexcept { return link_.local(); }

  // The receive token. try_take never waits (haptic); take spins with
  // short sleeps (main, bounded by the caller's timeout).
  bool try_take() noexcept;
  void take() noexcept;
  void give() noexcept;

  // [token holder] Drain at most max_datagrams; returns how many valid
  // measured_cp were taken. Every refusal is counted by reason; the first
  // of each reason is described in first_reject (for the log).
  uint32_t drain(uint32_t max_datagrams) noexcept;
  const ArmState& state() const noexcept { return state_; }
  // [token holder] The next measured_cp is taken whatever its Timestamp
  // (after a silence: the console may have restarted its clock).
  void accept_any_timestamp() noexcept { accept_any_stamp_ = true; }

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
  bool send_state_command(devio::StateCommand c) noexcept;

  devio::LinkCounters& counters() noexcept { return link_.counters(); }
  const devio::LinkCounters& counters() const noexcept { return link_.counters(); }

  // Description of a refusal reason's first occurrence, or "" (main thread
  // after drain, or the haptic thread: written once per reason, then read).
  bool take_new_reject_note(char* out, std::size_t size) noexcept;

 private:
  // True when the datagram carried a measured_cp (its sender is the arm's).
  bool process(const char* data, std::size_t n) noexcept;
  void note_reject(const devio::ParseError& e) noexcept;

  devio::UdpLink link_;
  std::atomic<int> owner_{0};          // 0 free, 1 taken
  std::atomic<uint64_t> dest_{0};      // (address << 16 | port) + 1, 0 = unknown
  ArmState state_;                     // token holder only
  char zero_[devio::kMaxDatagram + 1] = {};
  std::size_t zero_len_ = 0;
  // First occurrence of each refusal reason, for one log line each.
  uint32_t noted_ = 0;                 // token holder only
  char note_[160] = {};
  std::atomic<bool> note_ready_{false};
  uint32_t taken_cp_ = 0;
  // The newest measured_cp's Timestamp taken (token holder only).
  double last_cp_stamp_ = 0.0;
  bool have_cp_stamp_ = false;
  bool accept_any_stamp_ = false;
  uint32_t generic_button_bit_ = 0;
};

}  // namespace vfix::dvrk
