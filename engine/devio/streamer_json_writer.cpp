#include "devio/streamer_json_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstring>

namespace vfix::devio {

namespace {

// Appends into a fixed buffer; once anything does not fit, everything after
// is dropped and ok() is false.
class Out {
 public:
  Out(std::span<char> buffer) noexcept
      : p_(buffer.data()), cap_(buffer.size() < kMaxDatagram ? buffer.size() : kMaxDatagram) {}

  void text(std::string_view s) noexcept {
    if (!ok_ || s.size() > cap_ - n_) {
      ok_ = false;
      return;
    }
    if (!s.empty()) std::memcpy(p_ + n_, s.data(), s.size());
    n_ += s.size();
  }
  // A JSON string; the names written here are plain, but escape anyway.
  void quoted(std::string_view s) noexcept {
    text("\"");
    for (const char c : s) {
      if (c == '"' || c == '\\') {
        const char esc[2] = {'\\', c};
        text(std::string_view(esc, 2));
      } else if (static_cast<unsigned char>(c) < 0x20) {
        text("?");
      } else {
        text(std::string_view(&c, 1));
      }
    }
    text("\"");
  }
  void number(double v) noexcept {
    if (cisst_) {
      cisst_number(v);
      return;
    }
    if (!std::isfinite(v)) {
      ok_ = false;
      return;
    }
    if (v == 0.0) v = 0.0;  // -0 as 0
    char buf[40];
    const auto r = precision_ == 0
                       ? std::to_chars(buf, buf + sizeof buf, v)
                       : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision_);
    if (r.ec != std::errc()) {
      ok_ = false;
      return;
    }
    text(std::string_view(buf, static_cast<std::size_t>(r.ptr - buf)));
  }
  void boolean(bool b) noexcept { text(b ? "true" : "false"); }
  void vector(const double* a, int n) noexcept {
    text("[");
    for (int i = 0; i < n; ++i) {
      if (i > 0) text(",");
      number(a[i]);
    }
    text("]");
  }
  void matrix(const double* m) noexcept {
    text("[");
    for (int r = 0; r < 3; ++r) {
      if (r > 0) text(",");
      vector(m + 3 * r, 3);
    }
    text("]");
  }
  void set_precision(int p) noexcept { precision_ = p; }
  // cisst's format from here on (see the header).
  void set_cisst() noexcept { cisst_ = true; }
  std::size_t finish() const noexcept { return ok_ ? n_ : 0; }

 private:
  char* p_;
  std::size_t cap_;
  std::size_t n_ = 0;
  bool ok_ = true;
  int precision_ = 0;
  bool cisst_ = false;

  // jsoncpp 1.9.5 valueToString(double, false, 17, significantDigits).
  void cisst_number(double v) noexcept {
    if (std::isnan(v)) {
      text("null");
      return;
    }
    if (std::isinf(v)) {
      text(v > 0 ? "1e+9999" : "-1e+9999");
      return;
    }
    char buf[40];
    // to_chars with a precision is printf's %.*g in the C locale.
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
    if (r.ec != std::errc()) {
      ok_ = false;
      return;
    }
    const std::string_view t(buf, static_cast<std::size_t>(r.ptr - buf));
    text(t);
    if (t.find('.') == std::string_view::npos && t.find('e') == std::string_view::npos) text(".0");
  }
};

void half(Out& o, const char* key, const HalfPlaneGains& g) noexcept {
  o.text(",\"");
  o.text(key);
  o.text("\":{\"Bias\":");
  o.vector(g.Bias, 3);
  o.text(",\"D\":");
  o.vector(g.D, 3);
  o.text(",\"Deadband\":");
  o.vector(g.Deadband, 3);
  o.text(",\"P\":");
  o.vector(g.P, 3);
  o.text("}");
}

std::size_t servo_ci_at(const CartesianImpedance& ci, std::span<char> out, int precision) noexcept {
  Out o(out);
  o.set_precision(precision);
  // Keys in jsoncpp's (sorted) order, so a capture of vfix's datagrams
  // reads like the streamer's own.
  o.text("{\"servo_ci\":{\"ForceOrientation\":");
  o.matrix(ci.ForceOrientation);
  o.text(",\"ForcePosition\":");
  o.vector(ci.ForcePosition, 3);
  half(o, "OrientationNegative", ci.OrientationNegative);
  half(o, "OrientationPositive", ci.OrientationPositive);
  half(o, "PositionNegative", ci.PositionNegative);
  half(o, "PositionPositive", ci.PositionPositive);
  o.text(",\"TorqueOrientation\":");
  o.matrix(ci.TorqueOrientation);
  o.text("}}");
  return o.finish();
}

}  // namespace

std::size_t write_servo_ci(const CartesianImpedance& ci, std::span<char> out,
                           int* precision_used) noexcept {
  if (!impedance_finite(ci)) return 0;
  for (const int precision : {0, 12, 9, 6}) {
    const std::size_t n = servo_ci_at(ci, out, precision);
    if (n > 0) {
      if (precision_used != nullptr) *precision_used = precision;
      return n;
    }
  }
  return 0;
}

std::size_t write_measured_cp(const PoseMessage& pose, std::string_view moving_frame,
                              std::string_view reference_frame, std::span<char> out,
                              bool automatic_timestamp) noexcept {
  Out o(out);
  o.set_cisst();
  o.text("{\"measured_cp\":{\"AutomaticTimestamp\":");
  o.boolean(automatic_timestamp);
  o.text(",\"MovingFrame\":");
  o.quoted(moving_frame);
  o.text(",\"Position\":{\"Rotation\":");
  o.matrix(pose.R);
  o.text(",\"Translation\":");
  o.vector(pose.p, 3);
  o.text("},\"ReferenceFrame\":");
  o.quoted(reference_frame);
  o.text(",\"Timestamp\":");
  o.number(pose.timestamp);
  o.text(",\"Valid\":");
  o.boolean(pose.valid);
  o.text("}}\n");
  return o.finish();
}

std::size_t write_measured_cv(const TwistMessage& twist, double timestamp,
                              std::string_view moving_frame, std::string_view reference_frame,
                              std::span<char> out, bool automatic_timestamp) noexcept {
  Out o(out);
  o.set_cisst();
  o.text("{\"measured_cv\":{\"AutomaticTimestamp\":");
  o.boolean(automatic_timestamp);
  o.text(",\"MovingFrame\":");
  o.quoted(moving_frame);
  o.text(",\"ReferenceFrame\":");
  o.quoted(reference_frame);
  o.text(",\"Timestamp\":");
  o.number(timestamp);
  o.text(",\"Valid\":");
  o.boolean(twist.valid);
  o.text(",\"VelocityAngular\":");
  o.vector(twist.w, 3);
  o.text(",\"VelocityLinear\":");
  o.vector(twist.v, 3);
  o.text("}}\n");
  return o.finish();
}

std::size_t write_operating_state(const OperatingStateMessage& state, std::string_view sub_state,
                                  double timestamp, bool automatic_timestamp,
                                  std::span<char> out) noexcept {
  static constexpr const char* kNames[] = {"UNDEFINED", "DISABLED", "ENABLED", "PAUSED", "FAULT"};
  Out o(out);
  o.set_cisst();
  o.text("{\"operating_state\":{\"AutomaticTimestamp\":");
  o.boolean(automatic_timestamp);
  o.text(",\"IsBusy\":");
  o.boolean(state.is_busy);
  o.text(",\"IsHomed\":");
  o.boolean(state.is_homed);
  o.text(",\"State\":");
  o.quoted(kNames[static_cast<int>(state.state)]);
  o.text(",\"SubState\":");
  o.quoted(sub_state);
  o.text(",\"Timestamp\":");
  o.number(timestamp);
  o.text(",\"Valid\":true}}\n");
  return o.finish();
}

std::size_t write_button(std::string_view event_name, std::span<char> out) noexcept {
  Out o(out);
  o.text("{");
  o.quoted(event_name);
  o.text(":null}\n");
  return o.finish();
}

}  // namespace vfix::devio
