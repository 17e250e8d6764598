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
void append(char* out, std::size_t size, std::size_t& n, const devio::Endpoint& e) noexcept {
  char text[24];
  devio::format_endpoint(e, text, sizeof text);
  append(out, size, n, text);
}

// s on the steady clock: what a Timestamp's lead is measured against.
double steady_s() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

bool StreamerLink::open(const StreamerLinkOptions& o, std::string& error) {
  o_ = o;
  if (!link_.open(o.listen, o.allow_network, error)) return false;
  // Every port of the streamer's host reaches the parser: the pedal
  // streamers send from ports of their own. The pin is applied above it.
  link_.set_peer(devio::Endpoint{o.streamer_address, 0}, false);
  // A new session: nothing of the last one's streamer is kept.
  state_ = ArmState{};
  pinned_ = o.streamer_port != 0;
  pin_ = devio::Endpoint{o.streamer_address, o.streamer_port};
  second_heard_ = false;
  dest_.store(0, std::memory_order_release);
  have_cp_stamp_ = false;
  accept_any_stamp_ = false;
  run_ = 0;
  noted_ = 0;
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
  // One clock reading per drain: a Timestamp's lead needs no finer one
  // than the bound it is held to.
  const double now = steady_s();
  for (uint32_t i = 0; i < max_datagrams; ++i) {
    std::size_t n = 0;
    const uint64_t foreign = link_.counters().count_of(devio::Reject::kForeignSender);
    // keep_spare 1: what the streamer's own 1024-byte buffer allows.
    const auto r = link_.receive(buffer, n, 1);
    if (r == devio::UdpLink::Received::kNothing) break;
    if (r == devio::UdpLink::Received::kRejected) {
      // Another host: the link refused it before any parsing; say so once.
      if (link_.counters().count_of(devio::Reject::kForeignSender) != foreign &&
          begin_note(kNoteForeignAddress)) {
        std::size_t k = 0;
        append(note_, sizeof note_, k, "dvrk_mtm: datagrams from ");
        append(note_, sizeof note_, k, link_.last_foreign());
        append(note_, sizeof note_, k,
               ", not the streamer's host (parameter host): refused, counted as foreign sender");
        end_note();
      }
      continue;
    }
    process(reinterpret_cast<const char*>(buffer), n, link_.last_sender(), now);
  }
  return taken_cp_;
}

void StreamerLink::process(const char* data, std::size_t n, const devio::Endpoint& from,
                           double now) noexcept {
  // The link counted it as received; a refusal moves it to its reason.
  const bool from_pin = pinned_ && from == pin_;
  devio::StreamerMessage m;
  devio::ParseError e;
  if (!devio::parse_streamer_datagram(std::string_view(data, n), m, e)) {
    // From anyone but the pinned streamer it is not the streamer's fault.
    if (pinned_ && !from_pin)
      refuse_foreign(from, false);
    else
      refuse(e);
    return;
  }
  const bool arm_state = m.has_cp || m.has_cv || m.has_operating_state;
  if (pinned_ && !from_pin) {
    // A pedal streamer: its events, nothing else, and never a reply.
    if (!arm_state && m.button_count > 0 && o_.pedal_streamers) {
      apply(m, false);
      return;
    }
    refuse_foreign(from, arm_state);
    return;
  }
  if (!pinned_ && !m.has_cp) {
    // Before the pin: pedal events from any port of the host; the arm's
    // other state only from the streamer its first measured_cp pins (the
    // next period repeats it).
    if (o_.pedal_streamers) apply(m, false);
    return;
  }
  if (m.has_cp && m.cp.valid) {
    devio::ParseError stamp;
    if (!judge_stamp(m.cp.timestamp, now, stamp)) {
      refuse(stamp);
      return;
    }
    if (!pinned_) {
      pinned_ = true;
      pin_ = from;
    }
    // Replies go to the pinned streamer only, whoever else speaks.
    dest_.store(pack(pin_), std::memory_order_release);
  } else if (!pinned_) {
    // A measured_cp not Valid pins nothing (and carries no pose).
    apply(m, false);
    return;
  }
  apply(m, true);
}

void StreamerLink::apply(const devio::StreamerMessage& m, bool arm_state) noexcept {
  if (arm_state) {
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
  }
  for (uint32_t b = 0; b < m.button_count; ++b) {
    const devio::ButtonMessage& bm = m.buttons[b];
    if (bm.generic) {
      // Every dVRK button interface names its event "Button" and a stock
      // streamer sends it as null, press and release alike: which pedal,
      // and whether it went down or up, cannot be told.
      ++state_.generic_buttons;
      if (begin_note(kNoteGenericButton)) {
        std::size_t k = 0;
        append(note_, sizeof note_, k,
               "dvrk_mtm: note: a {\"Button\":...} event from the streamer: stock button events carry no "
               "press or release (cisst's prmEventButton has no JSON), so no pedal changes; pedals need "
               "pedal_link: \"ros\"");
        end_note();
      }
      continue;
    }
    const uint32_t bit = bm.bit;
    if (bm.event == devio::ButtonEvent::kPressed) state_.buttons |= bit;
    if (bm.event == devio::ButtonEvent::kReleased) state_.buttons &= ~bit;
    // CLICKED, DOUBLE_CLICKED, UNDEFINED and no Type change no level.
  }
}

bool StreamerLink::judge_stamp(double stamp, double now, devio::ParseError& e) noexcept {
  const double lead = stamp - now;
  if (!have_cp_stamp_) {
    take_stamp(stamp, lead, true);
    return true;
  }
  // The arm's clock and this one run at the same rate: a genuine sample
  // leads ours by no more than the first ones did (transit only delays).
  const bool jump = lead > max_lead_ + o_.max_timestamp_jump;
  const bool after = stamp > last_cp_stamp_;
  if (!jump && (after || accept_any_stamp_)) {
    take_stamp(stamp, lead, accept_any_stamp_);
    return true;
  }
  if (!jump && stamp == last_cp_stamp_) {
    // The streamer re-sends an unchanged sample under load: a repeat,
    // refused (it must not refresh the watchdog), not a sign of anything.
    e.set(devio::Reject::kSequence, "a Timestamp after the last one taken (this one repeats it)",
          "measured_cp.Timestamp");
    return false;
  }
  // Stale, or too far ahead: refused, unless the refused ones agree among
  // themselves and so show the streamer's clock, and the last one taken
  // was the outlier.
  if (run_ > 0 && stamp > run_stamp_ && stamp - run_stamp_ <= (now - run_now_) + o_.max_timestamp_jump)
    ++run_;
  else
    run_ = 1;
  run_stamp_ = stamp;
  run_now_ = now;
  if (run_ >= kRebaseAfter) {
    take_stamp(stamp, lead, true);
    if (begin_note(kNoteRebase)) {
      std::size_t k = 0;
      append(note_, sizeof note_, k,
             "dvrk_mtm: measured_cp Timestamps in a row disagreed with the one taken before them: it "
             "was an outlier (refused ones counted); following the streamer's clock again");
      end_note();
    }
    return true;
  }
  if (jump)
    e.set(devio::Reject::kValue,
          "a Timestamp at most max_timestamp_jump ahead of the streamer's clock as seen so far",
          "measured_cp.Timestamp");
  else
    e.set(devio::Reject::kSequence, "a Timestamp after the last one taken (this one is stale)",
          "measured_cp.Timestamp");
  return false;
}

void StreamerLink::take_stamp(double stamp, double lead, bool rebase) noexcept {
  last_cp_stamp_ = stamp;
  max_lead_ = rebase || !(lead <= max_lead_) ? lead : max_lead_;
  have_cp_stamp_ = true;
  accept_any_stamp_ = false;
  run_ = 0;
}

void StreamerLink::refuse(const devio::ParseError& e) noexcept {
  link_.counters().received.fetch_sub(1, std::memory_order_relaxed);
  link_.counters().count(e.reason);
  note_reject(e);
}

void StreamerLink::refuse_foreign(const devio::Endpoint& from, bool arm_state) noexcept {
  link_.counters().received.fetch_sub(1, std::memory_order_relaxed);
  link_.counters().count(devio::Reject::kForeignSender);
  if (!arm_state) return;
  if (!second_heard_) {
    second_heard_ = true;
    second_ = from;
  }
  if (begin_note(kNoteSecondStreamer)) {
    std::size_t k = 0;
    append(note_, sizeof note_, k, "dvrk_mtm: a second streamer at ");
    append(note_, sizeof note_, k, from);
    append(note_, sizeof note_, k, " sends the arm's state; the link is pinned to the streamer at ");
    append(note_, sizeof note_, k, pin_);
    append(note_, sizeof note_, k, ": its datagrams are refused (counted as foreign sender)");
    end_note();
  }
}

bool StreamerLink::begin_note(uint32_t kind) noexcept {
  // One pending note at a time; a kind not written now is written the
  // next time it happens.
  if ((noted_ & kind) != 0 || note_ready_.load(std::memory_order_acquire)) return false;
  noted_ |= kind;
  note_[0] = '\0';
  return true;
}

void StreamerLink::note_reject(const devio::ParseError& e) noexcept {
  if (!begin_note(1u << static_cast<uint32_t>(e.reason))) return;
  std::size_t n = 0;
  append(note_, sizeof note_, n, "dvrk_mtm: refused a datagram from the streamer (");
  append(note_, sizeof note_, n, devio::reject_name(e.reason));
  append(note_, sizeof note_, n, ") at '");
  append(note_, sizeof note_, n, e.field);
  append(note_, sizeof note_, n, "': expected ");
  append(note_, sizeof note_, n, e.what);
  append(note_, sizeof note_, n, "; later ones are only counted");
  end_note();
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

}  // namespace vfix::dvrk
