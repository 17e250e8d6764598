// Writers of the sawSocketStreamer's JSON into a caller's fixed buffer,
// compact as jsoncpp's FastWriter: what vfix sends the streamer (servo_ci,
// state_command) and what the emulator sends vfix (measured_cp,
// measured_cv, operating_state, button events). Each returns the length
// written, or 0 when the datagram would not fit in kMaxDatagram bytes (or
// the buffer) or a number is not finite; nothing is ever truncated.
//
// Numbers are written with the shortest text that reads back to the same
// double; servo_ci falls back to 12, then 9, then 6 significant digits only
// if a full-precision one would pass 1023 bytes.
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

std::size_t write_state_command(StateCommand command, std::span<char> out) noexcept;

// Emulator side, shaped as the streamer sends them (mtsGenericObject's
// AutomaticTimestamp, Timestamp and Valid included).
std::size_t write_measured_cp(const PoseMessage& pose, std::string_view moving_frame,
                              std::string_view reference_frame, std::span<char> out) noexcept;
std::size_t write_measured_cv(const TwistMessage& twist, double timestamp,
                              std::string_view moving_frame, std::string_view reference_frame,
                              std::span<char> out) noexcept;
std::size_t write_operating_state(const OperatingStateMessage& state, double timestamp,
                                  std::span<char> out) noexcept;
// {"<event_name>": {...,"Type":"PRESSED"}}; with_type false: the payload a
// stock prmEventButton gives (the mtsGenericObject fields only).
std::size_t write_button(std::string_view event_name, ButtonEvent event, double timestamp,
                         bool with_type, std::span<char> out) noexcept;

}  // namespace vfix::devio
