#include "devio/slave_packet.hpp"

#include <zlib.h>

#include <cmath>
#include <cstring>

namespace vfix::devio::slave {

namespace {

// The bytes before the checksum field.
constexpr std::size_t kCovered = kPacketBytes - sizeof(double);

// Little-endian on the wire whatever the host is (Simulink's targets are x86).
double load_le(const std::byte* p) noexcept {
  uint64_t u = 0;
  for (int i = 7; i >= 0; --i) u = (u << 8) | static_cast<uint64_t>(p[i]);
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}
void store_le(std::byte* p, double d) noexcept {
  uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::byte>((u >> (8 * i)) & 0xffu);
}

class Writer {
 public:
  explicit Writer(std::span<std::byte, kPacketBytes> out) noexcept : out_(out) {}
  void put(std::size_t i, double v) noexcept { store_le(out_.data() + i * sizeof(double), v); }
  void put3(std::size_t i, const double (&v)[3]) noexcept {
    for (std::size_t k = 0; k < 3; ++k) put(i + k, v[k]);
  }
  void header(PacketType type, uint32_t sequence) noexcept {
    for (std::size_t i = 0; i < kFields; ++i) put(i, 0.0);  // spares are 0
    put(idx::kMagic, kMagic);
    put(idx::kVersion, kVersion);
    put(idx::kType, static_cast<double>(static_cast<uint32_t>(type)));
    put(idx::kSequence, static_cast<double>(sequence));
  }
  void seal() noexcept { slave::seal(out_); }

 private:
  std::span<std::byte, kPacketBytes> out_;
};

DecodeResult fail(Reject r, const char* detail) noexcept { return DecodeResult{false, r, detail}; }
constexpr DecodeResult kOk{true, Reject::kCount, ""};

bool is_uint32(double v) noexcept {
  return v >= 0.0 && v <= kMaxSequence && v == std::floor(v);
}
bool within(double v, double bound) noexcept { return std::isfinite(v) && std::fabs(v) <= bound; }
bool within3(const double* v, double bound) noexcept {
  return within(v[0], bound) && within(v[1], bound) && within(v[2], bound);
}
bool is_mode(double v) noexcept {
  return v == static_cast<double>(Mode::kHold) || v == static_cast<double>(Mode::kServoCp) ||
         v == static_cast<double>(Mode::kAdmittance);
}

// Length, header, spares and checksum: what both packets check alike.
DecodeResult check_frame(std::span<const std::byte> in, PacketType type, std::size_t spare_first,
                         double (&f)[kFields]) noexcept {
  if (in.size() != kPacketBytes)
    return fail(Reject::kLength, "packet length: expected exactly 192 bytes (24 float64)");
  for (std::size_t i = 0; i < kFields; ++i) f[i] = load_le(in.data() + i * sizeof(double));
  if (f[idx::kMagic] != kMagic)
    return fail(Reject::kMalformed, "field 0 (magic): expected 1447446611 ('VFXS')");
  if (f[idx::kVersion] != kVersion)
    return fail(Reject::kMalformed, "field 1 (version): expected protocol version 1");
  if (f[idx::kType] != static_cast<double>(static_cast<uint32_t>(type)))
    return fail(Reject::kMalformed, type == PacketType::kCommand
                                        ? "field 2 (type): expected 1 (command packet)"
                                        : "field 2 (type): expected 2 (state packet)");
  const double sum = f[idx::kChecksum];
  if (!is_uint32(sum) ||
      static_cast<uint32_t>(sum) != crc32(in.first(kCovered)))
    return fail(Reject::kChecksum,
                "field 23 (checksum): expected the CRC-32 of bytes 0..183 as an integer");
  for (std::size_t i = spare_first; i < idx::kChecksum; ++i)
    if (f[i] != 0.0) return fail(Reject::kMalformed, "spare fields: expected 0 (reserved)");
  if (!is_uint32(f[idx::kSequence]))
    return fail(Reject::kValue, "field 3 (sequence): expected an integer 0..4294967295");
  return kOk;
}

}  // namespace

// zlib's: the wire format is defined as what it computes, and the CRC
// then has one implementation in vfix. Fit for the haptic thread: its
// tables are static arrays (no allocation, no lock), and it is a bounded
// loop over the 184 covered bytes (the rt guard's no-allocation tests of
// the slave plugin run it).
uint32_t crc32(std::span<const std::byte> data) noexcept {
  if (data.empty()) return 0;  // zlib's value too; data() may be null here
  return static_cast<uint32_t>(
      ::crc32_z(0, reinterpret_cast<const Bytef*>(data.data()), data.size()));
}

double field(std::span<const std::byte, kPacketBytes> p, std::size_t i) noexcept {
  return i < kFields ? load_le(p.data() + i * sizeof(double)) : 0.0;
}

void set_field(std::span<std::byte, kPacketBytes> p, std::size_t i, double v) noexcept {
  if (i < kFields) store_le(p.data() + i * sizeof(double), v);
}

void seal(std::span<std::byte, kPacketBytes> p) noexcept {
  const uint32_t c = crc32(std::span<const std::byte>(p.data(), kCovered));
  store_le(p.data() + kCovered, static_cast<double>(c));
}

void encode(const CommandPacket& in, std::span<std::byte, kPacketBytes> out) noexcept {
  Writer w(out);
  w.header(PacketType::kCommand, in.sequence);
  w.put(idx::kTSend, in.t_send);
  w.put(idx::kMode, static_cast<double>(static_cast<uint32_t>(in.mode)));
  w.put3(idx::kXDes, in.x_des);
  w.put3(idx::kVDes, in.v_des);
  w.put(idx::kFDes, in.f_des);
  w.put3(idx::kNd, in.n_d);
  w.put(idx::kGain, in.admittance_gain);
  w.seal();
}

void encode(const StatePacket& in, std::span<std::byte, kPacketBytes> out) noexcept {
  Writer w(out);
  w.header(PacketType::kState, in.sequence);
  w.put(idx::kAck, static_cast<double>(in.command_sequence));
  w.put(idx::kTSlave, in.t_slave);
  w.put3(idx::kPosition, in.position);
  w.put3(idx::kVelocity, in.velocity);
  w.put3(idx::kForce, in.force);
  w.put(idx::kStatus, static_cast<double>(in.status));
  w.put(idx::kStateMode, static_cast<double>(static_cast<uint32_t>(in.mode)));
  w.seal();
}

DecodeResult decode(std::span<const std::byte> in, CommandPacket& out) noexcept {
  double f[kFields];
  const DecodeResult frame = check_frame(in, PacketType::kCommand, idx::kCommandSpare, f);
  if (!frame) return frame;
  if (!within(f[idx::kTSend], kMaxAbsTime))
    return fail(Reject::kValue, "field 4 (t_send): expected a finite time in s");
  if (!is_mode(f[idx::kMode]))
    return fail(Reject::kValue, "field 5 (mode): expected 0 (hold), 2 (servo_cp) or 8 (admittance)");
  if (!within3(f + idx::kXDes, kMaxAbsPosition))
    return fail(Reject::kValue, "fields 6-8 (x_des): expected finite positions within 10 m");
  if (!within3(f + idx::kVDes, kMaxAbsVelocity))
    return fail(Reject::kValue, "fields 9-11 (v_des): expected finite velocities within 10 m/s");
  if (!within(f[idx::kFDes], kMaxAbsForce))
    return fail(Reject::kValue, "field 12 (f_des): expected a finite force within 1000 N");
  const double* n = f + idx::kNd;
  if (!within3(n, 1.0 + kUnitTolerance))
    return fail(Reject::kValue, "fields 13-15 (n_d): expected a unit vector or zero");
  const double norm = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (norm != 0.0 && std::fabs(norm - 1.0) > kUnitTolerance)
    return fail(Reject::kValue, "fields 13-15 (n_d): expected a unit vector or zero");
  if (!(f[idx::kGain] >= 0.0 && f[idx::kGain] <= kMaxAdmittanceGain))
    return fail(Reject::kValue, "field 16 (admittance_gain): expected 0 to 1 m/(N*s)");

  out.sequence = static_cast<uint32_t>(f[idx::kSequence]);
  out.t_send = f[idx::kTSend];
  out.mode = static_cast<Mode>(static_cast<uint32_t>(f[idx::kMode]));
  for (std::size_t k = 0; k < 3; ++k) {
    out.x_des[k] = f[idx::kXDes + k];
    out.v_des[k] = f[idx::kVDes + k];
    out.n_d[k] = n[k];
  }
  out.f_des = f[idx::kFDes];
  out.admittance_gain = f[idx::kGain];
  return kOk;
}

DecodeResult decode(std::span<const std::byte> in, StatePacket& out) noexcept {
  double f[kFields];
  const DecodeResult frame = check_frame(in, PacketType::kState, idx::kStateSpare, f);
  if (!frame) return frame;
  if (!is_uint32(f[idx::kAck]))
    return fail(Reject::kValue, "field 4 (command_sequence): expected an integer 0..4294967295");
  if (!within(f[idx::kTSlave], kMaxAbsTime))
    return fail(Reject::kValue, "field 5 (t_slave): expected a finite time in s");
  if (!within3(f + idx::kPosition, kMaxAbsPosition))
    return fail(Reject::kValue, "fields 6-8 (position): expected finite positions within 10 m");
  if (!within3(f + idx::kVelocity, kMaxAbsVelocity))
    return fail(Reject::kValue, "fields 9-11 (velocity): expected finite velocities within 10 m/s");
  if (!within3(f + idx::kForce, kMaxAbsForce))
    return fail(Reject::kValue, "fields 12-14 (force): expected finite forces within 1000 N");
  const double status = f[idx::kStatus];
  if (!is_uint32(status) || (static_cast<uint32_t>(status) & ~kStatusKnownBits) != 0)
    return fail(Reject::kValue, "field 15 (status): expected an integer of bits 0..5");
  if (!is_mode(f[idx::kStateMode]))
    return fail(Reject::kValue, "field 16 (mode): expected 0 (hold), 2 (servo_cp) or 8 (admittance)");

  out.sequence = static_cast<uint32_t>(f[idx::kSequence]);
  out.command_sequence = static_cast<uint32_t>(f[idx::kAck]);
  out.t_slave = f[idx::kTSlave];
  for (std::size_t k = 0; k < 3; ++k) {
    out.position[k] = f[idx::kPosition + k];
    out.velocity[k] = f[idx::kVelocity + k];
    out.force[k] = f[idx::kForce + k];
  }
  out.status = static_cast<uint32_t>(status);
  out.mode = static_cast<Mode>(static_cast<uint32_t>(f[idx::kStateMode]));
  return kOk;
}

}  // namespace vfix::devio::slave
