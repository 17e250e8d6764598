#include "streamer_link.hpp"

#include "devio/streamer_json_writer.hpp"

#include <chrono>
#include <cstring>
#include <thread>

namespace vfix::dvrk {

namespace {

uint64_t pack(const devio::Endpoint& e) noexcept {
  return ((static_cast<uint64_t>(e.address) << 16) | e.port) + 1;
}
devio::Endpoint unpack(uint64_t v) noexcept {
  --v;
  return devio::Endpoint{static_cast<uint32_t>(v >> 16), static_cast<uint16_t>(v & 0xffffu)};
}

// Bounded concatenation for log lines (no printf on the haptic thread).
void append(char* out, std::size_t size, std::size_t& n, const char* s) noexcept {
  while (*s != '\0' && n + 1 < size) out[n++] = *s++;
  out[n] = '\0';
}

}  // namespace

bool StreamerLink::open(const devio::Endpoint& listen, bool allow_network,
                        uint32_t streamer_address, uint32_t generic_button_bit,
                        std::string& error) {
  generic_button_bit_ = generic_button_bit;
  if (!link_.open(listen, allow_network, error)) return false;
  // The streamer sends from an ephemeral port: accept any port of its host.
  link_.set_peer(devio::Endpoint{streamer_address, 0}, true);
  zero_len_ = devio::write_servo_ci(devio::zero_impedance(), std::span<char>(zero_, sizeof zero_));
  return zero_len_ > 0;
}

bool StreamerLink::try_take() noexcept {
  int expected = 0;
  return owner_.compare_exchange_strong(expected, 1, std::memory_order_acquire,
                                        std::memory_order_relaxed);
}

void StreamerLink::take() noexcept {
  while (!try_take()) std::this_thread::sleep_for(std::chrono::microseconds(100));
}

void StreamerLink::give() noexcept { owner_.store(0, std::memory_order_release); }

uint32_t StreamerLink::drain(uint32_t max_datagrams) noexcept {
  taken_cp_ = 0;
  std::byte buffer[devio::kMaxDatagram + 1];
  for (uint32_t i = 0; i < max_datagrams; ++i) {
    std::size_t n = 0;
    // keep_spare 1: what the streamer's own 1024-byte buffer allows.
    const auto r = link_.receive(buffer, n, 1);
    if (r == devio::UdpLink::Received::kNothing) break;
    if (r == devio::UdpLink::Received::kRejected) continue;
    // Only the arm's streamer (the one sending measured_cp) takes
    // commands: a second streamer for the pedals, on the same host, has no
    // write-commands, and replying to it would lose every servo_ci.
    if (process(reinterpret_cast<const char*>(buffer), n))
      dest_.store(pack(link_.last_sender()), std::memory_order_release);
  }
  return taken_cp_;
}

bool StreamerLink::process(const char* data, std::size_t n) noexcept {
  devio::StreamerMessage m;
  devio::ParseError e;
  if (!devio::parse_streamer_datagram(std::string_view(data, n), m, e)) {
    // The link counted it as received; move it to its refusal.
    link_.counters().received.fetch_sub(1, std::memory_order_relaxed);
    link_.counters().count(e.reason);
    note_reject(e);
    return false;
  }
  if (m.has_cp && m.cp.valid && m.cp.has_timestamp) {
    // The arm's clock orders its samples: one that is not after the last
    // taken is stale (reordered) or repeated, and must not refresh the
    // watchdog. After a silence any is taken: the console may have restarted.
    if (have_cp_stamp_ && !accept_any_stamp_ && !(m.cp.timestamp > last_cp_stamp_)) {
      link_.counters().received.fetch_sub(1, std::memory_order_relaxed);
      devio::ParseError stale;
      stale.set(devio::Reject::kSequence,
                "a Timestamp after the last one taken (this one is stale or repeated)",
                "measured_cp.Timestamp");
      link_.counters().count(stale.reason);
      note_reject(stale);
      return false;
    }
    last_cp_stamp_ = m.cp.timestamp;
    have_cp_stamp_ = true;
    accept_any_stamp_ = false;
  }
  if (m.has_cp && m.cp.valid) {
    std::memcpy(state_.R, m.cp.R, sizeof state_.R);
    std::memcpy(state_.p, m.cp.p, sizeof state_.p);
    state_.has_cp = true;
    ++state_.cp_count;
    ++taken_cp_;
  }
  if (m.has_cv && m.cv.valid) {
    std::memcpy(state_.v, m.cv.v, sizeof state_.v);
    std::memcpy(state_.w, m.cv.w, sizeof state_.w);
    state_.has_cv = true;
  }
  if (m.has_operating_state) {
    state_.operating_state = m.operating_state;
    state_.has_operating_state = true;
  }
  for (uint32_t b = 0; b < m.button_count; ++b) {
    const devio::ButtonMessage& bm = m.buttons[b];
    const uint32_t bit = bm.generic ? generic_button_bit_ : bm.bit;
    if (bm.event == devio::ButtonEvent::kPressed) state_.buttons |= bit;
    if (bm.event == devio::ButtonEvent::kReleased) state_.buttons &= ~bit;
    // CLICKED, DOUBLE_CLICKED, UNDEFINED and no Type change no level.
  }
  return m.has_cp;
}

void StreamerLink::note_reject(const devio::ParseError& e) noexcept {
  const uint32_t bit = 1u << static_cast<uint32_t>(e.reason);
  if ((noted_ & bit) != 0 || note_ready_.load(std::memory_order_acquire)) return;
  noted_ |= bit;
  std::size_t n = 0;
  append(note_, sizeof note_, n, "dvrk_mtm: refused a datagram from the streamer (");
  append(note_, sizeof note_, n, devio::reject_name(e.reason));
  append(note_, sizeof note_, n, ") at '");
  append(note_, sizeof note_, n, e.field);
  append(note_, sizeof note_, n, "': expected ");
  append(note_, sizeof note_, n, e.what);
  append(note_, sizeof note_, n, "; later ones are only counted");
  note_ready_.store(true, std::memory_order_release);
}

bool StreamerLink::take_new_reject_note(char* out, std::size_t size) noexcept {
  if (!note_ready_.load(std::memory_order_acquire)) return false;
  std::size_t n = 0;
  append(out, size, n, note_);
  note_ready_.store(false, std::memory_order_release);
  return true;
}

bool StreamerLink::send(const char* data, std::size_t n) noexcept {
  const uint64_t d = dest_.load(std::memory_order_acquire);
  if (d == 0 || n == 0 || n > devio::kMaxDatagram) return false;
  return link_.send_to(unpack(d), std::as_bytes(std::span<const char>(data, n)));
}

bool StreamerLink::send_state_command(devio::StateCommand c) noexcept {
  char buf[128];
  const std::size_t n = devio::write_state_command(c, std::span<char>(buf, sizeof buf));
  return send(buf, n);
}

}  // namespace vfix::dvrk
