// libFuzzer target: the Cartesian slave's packet decoder (both packets).
// Whatever the bytes, decode returns a reason or a packet within the
// declared limits, and a packet it accepts survives encode/decode unchanged.
#include "devio/slave_packet.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace {

namespace wire = vfix::devio::slave;

void check(bool ok) {
  if (!ok) __builtin_trap();
}

bool in_limits(const double (&v)[3], double bound) {
  for (double x : v)
    if (!std::isfinite(x) || std::fabs(x) > bound) return false;
  return true;
}

void check_command(const wire::CommandPacket& c) {
  check(in_limits(c.x_des, wire::kMaxAbsPosition));
  check(in_limits(c.v_des, wire::kMaxAbsVelocity));
  check(std::isfinite(c.f_des) && std::fabs(c.f_des) <= wire::kMaxAbsForce);
  const double n = std::sqrt(c.n_d[0] * c.n_d[0] + c.n_d[1] * c.n_d[1] + c.n_d[2] * c.n_d[2]);
  check(n == 0.0 || std::fabs(n - 1.0) <= wire::kUnitTolerance);
  check(c.admittance_gain >= 0.0 && c.admittance_gain <= wire::kMaxAdmittanceGain);
  check(c.mode == wire::Mode::kHold || c.mode == wire::Mode::kServoCp ||
        c.mode == wire::Mode::kAdmittance);
}

void check_state(const wire::StatePacket& s) {
  check(in_limits(s.position, wire::kMaxAbsPosition));
  check(in_limits(s.velocity, wire::kMaxAbsVelocity));
  check(in_limits(s.force, wire::kMaxAbsForce));
  check((s.status & ~wire::kStatusKnownBits) == 0);
}

template <class P>
bool same(const P& a, const P& b) {
  wire::PacketBytes x, y;
  wire::encode(a, x);
  wire::encode(b, y);
  return x == y;
}

}  // namespace

namespace {

void decode_both(std::span<const std::byte> in) {
  wire::CommandPacket c;
  if (const wire::DecodeResult r = wire::decode(in, c)) {
    check_command(c);
    wire::PacketBytes b;
    wire::encode(c, b);
    wire::CommandPacket again;
    check(static_cast<bool>(wire::decode(b, again)) && same(c, again));
  } else {
    check(r.detail != nullptr && r.detail[0] != '\0');
  }
  wire::StatePacket s;
  if (const wire::DecodeResult r = wire::decode(in, s)) {
    check_state(s);
    wire::PacketBytes b;
    wire::encode(s, b);
    wire::StatePacket again;
    check(static_cast<bool>(wire::decode(b, again)) && same(s, again));
  } else {
    check(r.detail != nullptr && r.detail[0] != '\0');
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const std::byte> in(reinterpret_cast<const std::byte*>(data), size);
  decode_both(in);
  // A mutation almost never keeps the CRC right: seal a packet-sized input
  // too, so that the header, spare and value checks behind it are reached.
  if (size == wire::kPacketBytes) {
    wire::PacketBytes sealed;
    std::memcpy(sealed.data(), data, size);
    wire::seal(sealed);
    decode_both(sealed);
  }
  return 0;
}
