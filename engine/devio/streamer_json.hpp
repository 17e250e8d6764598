// The sawSocketStreamer's JSON messages for a dVRK arm, both ways, as fixed
// structs: what the streamer sends (measured_cp, measured_cv,
// operating_state and forwarded button events) and what a client sends it
// (servo_ci; state_command and body/servo_cf only to be seen as the stock
// streamer sees them). Readers here; writers in streamer_json_writer.
//
// Readers are strict: a wrong type, a missing field, a duplicated key,
// nesting or size beyond the limits is kMalformed; a well-formed value that
// cannot be used (null where jsoncpp writes a NaN, 1e+9999 for infinity, a
// rotation that is not one, a position outside any workspace) is kValue.
// Unknown keys are skipped and counted: a streamer configured with more
// read-commands than vfix uses is still usable.
//
// Thread: any. No allocation, no exceptions; bounded by kMaxTokens.
#pragma once

#include "devio/cartesian_impedance.hpp"
#include "devio/streamer_json_tokens.hpp"

#include <cstdint>
#include <string_view>

namespace vfix::devio {

// Beyond these the value is refused (kValue): no MTM reaches them.
inline constexpr double kMaxPosition = 10.0;         // m, per axis
inline constexpr double kMaxLinearVelocity = 10.0;   // m/s, per axis
inline constexpr double kMaxAngularVelocity = 100.0; // rad/s, per axis
inline constexpr double kRotationTolerance = 1e-3;   // max |R^T R - I| entry

// prmPositionCartesianGet
struct PoseMessage {
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, ReferenceFrame axes
  double p[3] = {0, 0, 0};                    // m
  double timestamp = 0.0;                     // s, the dVRK's clock (finite)
  // The payload carried one: always, once parse_streamer_datagram took it
  // (a measured_cp without a Timestamp is kMalformed).
  bool has_timestamp = false;
  bool valid = false;                         // the arm's Valid flag
};

// prmVelocityCartesianGet: VelocityLinear/VelocityAngular (cisst 1.x) or a
// 6-vector Velocity (the Eigen types of later cisst).
struct TwistMessage {
  double v[3] = {0, 0, 0};  // m/s
  double w[3] = {0, 0, 0};  // rad/s
  bool valid = false;
};

// prmOperatingState::StateType, by name ("ENABLED") or by number.
enum class OperatingState : uint8_t { kUndefined, kDisabled, kEnabled, kPaused, kFault };
struct OperatingStateMessage {
  OperatingState state = OperatingState::kUndefined;
  bool is_homed = false;
  bool is_busy = false;
};

// prmEventButton::EventType. kNoType: the payload carried none. cisst's
// prmEventButton has no JSON serializer of its own, so a stock streamer
// sends every press and release alike as {"Button":null} (golden file
// button_pressed.dgram): kNoType is all a stock console ever gives. Typed
// payloads ({"Type":"PRESSED"}) are parsed as a tolerance; no stock cisst
// writes them.
enum class ButtonEvent : uint8_t { kPressed, kReleased, kClicked, kDoubleClicked, kUndefined, kNoType };
struct ButtonMessage {
  uint32_t bit = 0;      // VFIX_BUTTON_* of the key; 0 for the generic "Button"
  bool generic = false;  // the key was "Button", the dVRK's own event name
  ButtonEvent event = ButtonEvent::kNoType;
};

// The button keys vfix maps, each to its VFIX_BUTTON_* bit: the console's
// event names (Clutch, Camera, OperatorPresent, Coag, BiCoag) and vfix's own
// pedal names. 0 for any other key (the generic "Button" included: see
// ButtonMessage::generic).
uint32_t button_bit(std::string_view key) noexcept;

inline constexpr uint32_t kMaxButtonsPerDatagram = 8;

struct StreamerMessage {
  bool has_cp = false, has_cv = false, has_operating_state = false;
  PoseMessage cp;
  TwistMessage cv;
  OperatingStateMessage operating_state;
  uint32_t button_count = 0;
  ButtonMessage buttons[kMaxButtonsPerDatagram];
  uint32_t unknown_keys = 0;  // skipped (other read-commands, unmapped events)
};

// [any thread] One datagram from the streamer. False, with the reason and
// field in `error`, when it must be dropped as a whole.
bool parse_streamer_datagram(std::string_view datagram, StreamerMessage& out,
                             ParseError& error) noexcept;

// The CRTK state commands (prmOperatingState::CommandType). The arm takes
// them as a std::string (mtsStdString), which cisst cannot read from JSON:
// over a stock streamer they arrive as "" and the arm refuses them, so
// vfix sends them over ROS 1 only (crtk_msgs/StringStamped).
enum class StateCommand : uint8_t { kEnable, kDisable, kHome, kUnhome, kPause, kResume };
const char* state_command_name(StateCommand c) noexcept;
// The command of that name; false for any other text ("" included).
bool state_command_from_name(std::string_view name, StateCommand& out) noexcept;

struct ClientMessage {
  bool has_servo_ci = false;
  // A "state_command" key, whatever its value: mtsStdString reads nothing
  // from JSON, so the stock streamer runs the command with "" (golden file
  // mtsStdString.dgram). No value is parsed.
  bool has_state_command = false;
  // A "body/servo_cf" key, whatever its value: prmForceCartesianSet reads
  // nothing from JSON either, so the arm gets a zero wrench.
  bool has_servo_cf = false;
  CartesianImpedance servo_ci;
  uint32_t unknown_keys = 0;  // the real streamer logs and ignores them
};

// [any thread] One datagram from a client (what the emulator reads). Every
// field of prmCartesianImpedance is required: vfix always sends them all.
bool parse_client_datagram(std::string_view datagram, ClientMessage& out,
                           ParseError& error) noexcept;

}  // namespace vfix::devio
