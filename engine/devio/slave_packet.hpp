// The Cartesian slave's wire format: fixed-size packets of packed
// little-endian float64, as a Simulink Real-Time model sends and receives
// them with its UDP Send/Receive and Byte Pack/Unpack blocks (every field a
// double, integers as exact integer-valued doubles, so one Byte Unpack of
// 24 doubles reads a whole packet), with the protocol version, a sequence
// number and a CRC-32 added by vfix. docs/devices.md has the
// byte-by-byte layout the Simulink side is built from.
//
// Threads: every function here is [any thread, real-time safe]: noexcept,
// no allocation, fixed work (one pass over 192 bytes).
#pragma once

#include "devio/udp_link.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace vfix::devio::slave {

// Field counts and sizes: both packets are 24 doubles, 192 bytes.
inline constexpr std::size_t kFields = 24;
inline constexpr std::size_t kPacketBytes = kFields * sizeof(double);
using PacketBytes = std::array<std::byte, kPacketBytes>;

// "VFXS" read as a big-endian uint32: field 0 of every packet.
inline constexpr double kMagic = 1447446611.0;  // 0x56465853
inline constexpr double kVersion = 1.0;
enum class PacketType : uint32_t { kCommand = 1, kState = 2 };

// Sequence numbers are uint32 carried exactly in a double; they wrap to 0.
inline constexpr double kMaxSequence = 4294967295.0;

// Command modes: the ABI's VFIX_CMD_* values on the wire.
enum class Mode : uint32_t {
  kHold = 0,        // VFIX_CMD_NONE: stop where you are (zero velocity)
  kServoCp = 2,     // VFIX_CMD_SERVO_CP: go to x_des with feed-forward v_des
  kAdmittance = 8,  // VFIX_CMD_ADMITTANCE: hybrid motion/force, the paper's Fig. 3
};

// Status word bits of a state packet (bits 6..31 reserved, sent as 0).
enum : uint32_t {
  kStatusEnabled = 1u << 0,        // motors on, the MLC running
  kStatusFault = 1u << 1,          // the slave stopped on a fault of its own
  kStatusForceLimit = 1u << 2,     // force limit hit: pushing further refused
  kStatusWatchdog = 1u << 3,       // no valid command for its watchdog: holding
  kStatusHomed = 1u << 4,          // the axes are referenced
  kStatusCommandValid = 1u << 5,   // command_sequence echoes a received command
  kStatusKnownBits = (1u << 6) - 1u,
};

// The declared limits the decoder enforces (a packet beyond them is
// refused as Reject::kValue). Wide on purpose: they stop garbage, not a
// workspace; the plugin and the slave apply their own, tighter bounds.
inline constexpr double kMaxAbsPosition = 10.0;     // m, per axis
inline constexpr double kMaxAbsVelocity = 10.0;     // m/s, per axis
inline constexpr double kMaxAbsForce = 1000.0;      // N, per axis (state) and |f_des|
inline constexpr double kMaxAdmittanceGain = 1.0;   // m/(N*s)
inline constexpr double kUnitTolerance = 1e-6;      // | |n_d| - 1 | for a unit n_d
inline constexpr double kMaxAbsTime = 1e9;          // s, sender clocks

// vfix -> slave.
struct CommandPacket {
  uint32_t sequence = 0;
  double t_send = 0.0;            // s, the sender's clock (vfix: engine time)
  Mode mode = Mode::kHold;
  double x_des[3] = {0, 0, 0};    // m, W (the slave's base frame)
  double v_des[3] = {0, 0, 0};    // m/s, W, feed-forward
  double f_des = 0.0;             // N, force the probe applies along n_d
  double n_d[3] = {0, 0, 0};      // unit force-controlled direction, or 0: pure motion
  double admittance_gain = 0.0;   // m/(N*s); 0: the slave's default
};

// slave -> vfix.
struct StatePacket {
  uint32_t sequence = 0;
  uint32_t command_sequence = 0;  // the last command applied (kStatusCommandValid)
  double t_slave = 0.0;           // s, the slave's clock
  double position[3] = {0, 0, 0}; // m, W: the probe's centre
  double velocity[3] = {0, 0, 0}; // m/s, W
  double force[3] = {0, 0, 0};    // N, W: force of the environment on the tool
  uint32_t status = 0;            // kStatus* bits
  Mode mode = Mode::kHold;        // the mode the slave is executing
};

// Why a packet was refused: the reason (one of the link's Reject slots) and
// a static sentence naming the field and what was expected.
struct DecodeResult {
  bool ok = false;
  Reject reason = Reject::kMalformed;
  const char* detail = "";
  explicit operator bool() const noexcept { return ok; }
};

// CRC-32 of IEEE 802.3 as zlib's crc32() computes it (reflected, polynomial
// 0xEDB88320, initial and final xor 0xFFFFFFFF): crc32("123456789") ==
// 0xCBF43926.
uint32_t crc32(std::span<const std::byte> data) noexcept;

// Encode into exactly kPacketBytes bytes, checksum included.
void encode(const CommandPacket& in, std::span<std::byte, kPacketBytes> out) noexcept;
void encode(const StatePacket& in, std::span<std::byte, kPacketBytes> out) noexcept;

// Decode and check: the length exactly (kLength), magic, version and type
// and that the spare fields are 0 (kMalformed), the checksum (kChecksum),
// then every field finite, integer where it is one, and within the
// declared limits (kValue). `out` is written only on success.
DecodeResult decode(std::span<const std::byte> in, CommandPacket& out) noexcept;
DecodeResult decode(std::span<const std::byte> in, StatePacket& out) noexcept;

// Wrap-aware sequence order (serial number arithmetic, RFC 1982): a is
// after b when (a - b) mod 2^32 lies in [1, 2^31).
inline bool sequence_after(uint32_t a, uint32_t b) noexcept {
  const uint32_t d = a - b;
  return d != 0 && d < 0x80000000u;
}

// The raw doubles of a packet (for tests and the fuzzer's checks): field i
// read or written in place, little-endian, no checks.
double field(std::span<const std::byte, kPacketBytes> p, std::size_t i) noexcept;
void set_field(std::span<std::byte, kPacketBytes> p, std::size_t i, double v) noexcept;
// Recompute and store the checksum of a hand-edited packet.
void seal(std::span<std::byte, kPacketBytes> p) noexcept;

// Field indices, shared by both packets where they coincide.
namespace idx {
inline constexpr std::size_t kMagic = 0, kVersion = 1, kType = 2, kSequence = 3;
inline constexpr std::size_t kChecksum = kFields - 1;
// Command
inline constexpr std::size_t kTSend = 4, kMode = 5, kXDes = 6, kVDes = 9, kFDes = 12, kNd = 13,
                             kGain = 16, kCommandSpare = 17;
// State
inline constexpr std::size_t kAck = 4, kTSlave = 5, kPosition = 6, kVelocity = 9, kForce = 12,
                             kStatus = 15, kStateMode = 16, kStateSpare = 17;
}  // namespace idx

}  // namespace vfix::devio::slave
