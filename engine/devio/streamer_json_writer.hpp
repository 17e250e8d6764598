// Writers of the sawSocketStreamer's JSON into a caller's fixed buffer,
// compact as jsoncpp's FastWriter, keys sorted as jsoncpp's std::map
// holds them. Each returns the length written, or 0 when the datagram
// would not fit in kMaxDatagram bytes (or the buffer); nothing is ever
// truncated.
//
// Two number formats:
// - vfix's own servo_ci (what vfix sends the arm): the shortest text that
//   reads back to the same double, falling back to 12, then 9, then 6
//   significant digits only if a full-precision one would pass 1023 bytes;
//   a number that is not finite writes nothing (0). Measured to the bit
//   against cisst's reader (golden servo_ci/ci_*.json), kept as is.
// - cisst's (every emulator-side writer, what a stock streamer sends):
//   jsoncpp 1.9.5's valueToString, i.e. printf "%.17g" (std::to_chars,
//   general, 17 digits, locale-free), ".0" appended when the text has
//   neither '.' nor 'e', -0 kept ("-0.0"), NaN as null, +-infinity as
//   +-1e+9999; FastWriter's trailing '\n'. These reproduce the golden
//   files of tests/devices/dvrk_mtm/golden/dvrk-wire byte for byte.
//
// Thread: any. No allocation (std::to_chars), no exceptions.
#pragma once

#include "devio/streamer_json.hpp"

#include <cstddef>
#include <span>
#include <string_view>

namespace vfix::devio {

// precision_used (optional): the significant digits it took (0: shortest
// round-trip, else 12, 9 or 6).
std::size_t write_servo_ci(const CartesianImpedance& ci, std::span<char> out,
                           int* precision_used = nullptr) noexcept;

// Emulator side, in cisst's format, shaped as the streamer sends them
// (mtsGenericObject's AutomaticTimestamp, Timestamp and Valid included).
// measured_cp's Timestamp is pose.timestamp.
std::size_t write_measured_cp(const PoseMessage& pose, std::string_view moving_frame,
                              std::string_view reference_frame, std::span<char> out,
                              bool automatic_timestamp = false) noexcept;
std::size_t write_measured_cv(const TwistMessage& twist, double timestamp,
                              std::string_view moving_frame, std::string_view reference_frame,
                              std::span<char> out, bool automatic_timestamp = false) noexcept;
// prmOperatingState: State by name, SubState (the arm's "HOMING" while it
// homes, else ""). The dVRK's arm leaves AutomaticTimestamp true and the
// Timestamp 0.0 (golden os_*.dgram).
std::size_t write_operating_state(const OperatingStateMessage& state, std::string_view sub_state,
                                  double timestamp, bool automatic_timestamp,
                                  std::span<char> out) noexcept;
// A prmEventButton write-event as a stock streamer forwards it, press and
// release alike: {"<event_name>":null}\n (prmEventButton has no JSON).
std::size_t write_button(std::string_view event_name, std::span<char> out) noexcept;

}  // namespace vfix::devio
