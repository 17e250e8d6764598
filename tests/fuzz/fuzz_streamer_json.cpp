// libFuzzer target: the sawSocketStreamer JSON readers (engine/devio), both
// directions, on any bytes. Whatever they accept must be usable: finite
// numbers, rotations, bounded positions, a measured_cp's Timestamp; and a
// servo_ci they accept must write back within 1023 bytes and read back to
// the same text.
#include "devio/streamer_json.hpp"
#include "devio/streamer_json_writer.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vfix::devio;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  StreamerMessage m;
  ParseError e;
  if (parse_streamer_datagram(text, m, e)) {
    check(size <= kMaxDatagram);
    if (m.has_cp) {
      for (double x : m.cp.p) check(std::isfinite(x) && std::fabs(x) <= kMaxPosition);
      for (double x : m.cp.R) check(std::isfinite(x));
      // Taken only with the arm's clock, and a finite one.
      check(m.cp.has_timestamp && std::isfinite(m.cp.timestamp));
    }
    if (m.has_cv)
      for (int i = 0; i < 3; ++i) check(std::isfinite(m.cv.v[i]) && std::isfinite(m.cv.w[i]));
    check(m.button_count <= kMaxButtonsPerDatagram);
  } else {
    check(e.what != nullptr && e.field[sizeof e.field - 1] == '\0');
  }
  ClientMessage c;
  if (parse_client_datagram(text, c, e) && c.has_servo_ci) {
    check(impedance_finite(c.servo_ci));
    char out[kMaxDatagram + 1];
    int precision = -1;
    const std::size_t n = write_servo_ci(c.servo_ci, std::span<char>(out, sizeof out), &precision);
    check(n > 0 && n <= kMaxDatagram);
    ClientMessage back;
    check(parse_client_datagram(std::string_view(out, n), back, e));
    // Written again, the same text: nothing lost but the digits dropped.
    char again[kMaxDatagram + 1];
    int precision2 = -1;
    const std::size_t n2 = write_servo_ci(back.servo_ci, std::span<char>(again, sizeof again), &precision2);
    if (precision == 0) check(n2 == n && std::string_view(again, n2) == std::string_view(out, n));
  }
  return 0;
}
