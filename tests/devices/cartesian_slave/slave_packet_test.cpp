// The Cartesian slave's wire format: the layout the Simulink side is built
// from, round trips, and every reason a packet is refused.
#include "devio/slave_packet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace vfix::devio::slave {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

CommandPacket sample_command() {
  CommandPacket c;
  c.sequence = 4000000000u;
  c.t_send = 12.5;
  c.mode = Mode::kAdmittance;
  c.x_des[0] = 0.01;
  c.x_des[1] = -0.02;
  c.x_des[2] = 0.003;
  c.v_des[0] = 0.001;
  c.f_des = 0.7;
  c.n_d[2] = -1.0;
  c.admittance_gain = 0.02;
  return c;
}

StatePacket sample_state() {
  StatePacket s;
  s.sequence = 77;
  s.command_sequence = 76;
  s.t_slave = 3.25;
  s.position[0] = 0.001;
  s.position[1] = 0.002;
  s.position[2] = 0.003;
  s.velocity[2] = -0.004;
  s.force[2] = 0.69;
  s.status = kStatusEnabled | kStatusHomed | kStatusCommandValid;
  s.mode = Mode::kAdmittance;
  return s;
}

template <class P>
PacketBytes encoded(const P& p) {
  PacketBytes b;
  encode(p, b);
  return b;
}

// Edit one field and re-seal, so that only that field is wrong.
template <class P>
PacketBytes with_field(const P& p, std::size_t i, double v) {
  PacketBytes b = encoded(p);
  set_field(b, i, v);
  seal(b);
  return b;
}

template <class P>
DecodeResult decode_bytes(std::span<const std::byte> b) {
  P out;
  return decode(b, out);
}

TEST(SlavePacket, Crc32IsZlibs) {
  const std::string check = "123456789";
  EXPECT_EQ(crc32(std::as_bytes(std::span(check.data(), check.size()))), 0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
}

TEST(SlavePacket, LayoutIsLittleEndianFloat64) {
  EXPECT_EQ(kPacketBytes, 192u);
  const PacketBytes b = encoded(sample_command());
  // Field 0 (bytes 0-7) is the magic 1447446611.0 = 0x41D5919214C00000, little-endian.
  const unsigned char magic[8] = {0x00, 0x00, 0xC0, 0x14, 0x92, 0x91, 0xD5, 0x41};
  EXPECT_EQ(std::memcmp(b.data(), magic, 8), 0);
  EXPECT_EQ(field(b, idx::kVersion), 1.0);
  EXPECT_EQ(field(b, idx::kType), 1.0);
  EXPECT_EQ(field(b, idx::kSequence), 4000000000.0);
  EXPECT_EQ(field(b, idx::kMode), 8.0);
  EXPECT_EQ(field(b, idx::kXDes + 1), -0.02);  // bytes 56-63
  EXPECT_EQ(field(b, idx::kNd + 2), -1.0);     // bytes 120-127
  EXPECT_EQ(field(b, idx::kGain), 0.02);       // bytes 128-135
  for (std::size_t i = idx::kCommandSpare; i < idx::kChecksum; ++i) EXPECT_EQ(field(b, i), 0.0);
  // Field 23 (bytes 184-191) is the CRC-32 of bytes 0-183.
  EXPECT_EQ(field(b, idx::kChecksum),
            static_cast<double>(crc32(std::span<const std::byte>(b.data(), 184))));
  const PacketBytes s = encoded(sample_state());
  EXPECT_EQ(field(s, idx::kType), 2.0);
  EXPECT_EQ(field(s, idx::kAck), 76.0);
  EXPECT_EQ(field(s, idx::kForce + 2), 0.69);  // bytes 112-119
  EXPECT_EQ(field(s, idx::kStatus), 49.0);     // bytes 120-127
}

TEST(SlavePacket, CommandRoundTrips) {
  const CommandPacket in = sample_command();
  CommandPacket out;
  const PacketBytes b = encoded(in);
  ASSERT_TRUE(decode(b, out));
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.t_send, in.t_send);
  EXPECT_EQ(out.mode, in.mode);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(out.x_des[k], in.x_des[k]);
    EXPECT_EQ(out.v_des[k], in.v_des[k]);
    EXPECT_EQ(out.n_d[k], in.n_d[k]);
  }
  EXPECT_EQ(out.f_des, in.f_des);
  EXPECT_EQ(out.admittance_gain, in.admittance_gain);
}

TEST(SlavePacket, StateRoundTrips) {
  const StatePacket in = sample_state();
  StatePacket out;
  ASSERT_TRUE(decode(encoded(in), out));
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.command_sequence, in.command_sequence);
  EXPECT_EQ(out.t_slave, in.t_slave);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(out.position[k], in.position[k]);
    EXPECT_EQ(out.velocity[k], in.velocity[k]);
    EXPECT_EQ(out.force[k], in.force[k]);
  }
  EXPECT_EQ(out.status, in.status);
  EXPECT_EQ(out.mode, in.mode);
}

TEST(SlavePacket, RefusesAWrongLength) {
  const PacketBytes b = encoded(sample_command());
  for (std::size_t n : {std::size_t{0}, std::size_t{8}, std::size_t{191}}) {
    const DecodeResult r = decode_bytes<CommandPacket>(std::span<const std::byte>(b.data(), n));
    EXPECT_FALSE(r);
    EXPECT_EQ(r.reason, Reject::kLength) << n;
    EXPECT_NE(std::string(r.detail).find("192 bytes"), std::string::npos);
  }
  std::vector<std::byte> longer(b.begin(), b.end());
  longer.push_back(std::byte{0});
  EXPECT_EQ(decode_bytes<StatePacket>(longer).reason, Reject::kLength);
}

TEST(SlavePacket, RefusesAForeignHeader) {
  const CommandPacket c = sample_command();
  struct Case {
    std::size_t field;
    double value;
    const char* names;
  };
  for (const Case& k : {Case{idx::kMagic, 1.0, "magic"}, Case{idx::kMagic, kNan, "magic"},
                        Case{idx::kVersion, 2.0, "version"}, Case{idx::kType, 2.0, "type"},
                        Case{idx::kCommandSpare, 1.0, "spare"},
                        Case{idx::kChecksum - 1, -0.0 + 1e-300, "spare"}}) {
    const DecodeResult r = decode_bytes<CommandPacket>(with_field(c, k.field, k.value));
    EXPECT_EQ(r.reason, Reject::kMalformed) << k.names;
    EXPECT_NE(std::string(r.detail).find(k.names), std::string::npos) << r.detail;
  }
  // A state handed to the command decoder, and the other way round.
  EXPECT_EQ(decode_bytes<CommandPacket>(encoded(sample_state())).reason, Reject::kMalformed);
  EXPECT_EQ(decode_bytes<StatePacket>(encoded(c)).reason, Reject::kMalformed);
}

TEST(SlavePacket, RefusesABadChecksum) {
  PacketBytes b = encoded(sample_state());
  b[100] ^= std::byte{0x10};  // a bit of the force
  DecodeResult r = decode_bytes<StatePacket>(b);
  EXPECT_EQ(r.reason, Reject::kChecksum);
  EXPECT_NE(std::string(r.detail).find("checksum"), std::string::npos);
  for (double bad : {kNan, -1.0, 0.5, 4294967296.0}) {
    PacketBytes c = encoded(sample_state());
    set_field(c, idx::kChecksum, bad);
    EXPECT_EQ(decode_bytes<StatePacket>(c).reason, Reject::kChecksum) << bad;
  }
  // Every single-bit error past the header is caught by the CRC.
  const PacketBytes good = encoded(sample_command());
  for (std::size_t byte = 24; byte < 184; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      PacketBytes e = good;
      e[byte] ^= static_cast<std::byte>(1u << bit);
      ASSERT_EQ(decode_bytes<CommandPacket>(e).reason, Reject::kChecksum) << byte << ":" << bit;
    }
  }
}

TEST(SlavePacket, RefusesBadCommandValues) {
  const CommandPacket c = sample_command();
  struct Case {
    std::size_t field;
    double value;
    const char* names;
  };
  const Case cases[] = {
      {idx::kSequence, 1.5, "sequence"},    {idx::kSequence, -1.0, "sequence"},
      {idx::kSequence, 4294967296.0, "sequence"},
      {idx::kTSend, kInf, "t_send"},        {idx::kMode, 1.0, "mode"},
      {idx::kMode, 4.0, "mode"},            {idx::kMode, kNan, "mode"},
      {idx::kXDes, kNan, "x_des"},          {idx::kXDes + 2, 11.0, "x_des"},
      {idx::kVDes + 1, -kInf, "v_des"},     {idx::kVDes, 10.5, "v_des"},
      {idx::kFDes, kNan, "f_des"},          {idx::kFDes, -1001.0, "f_des"},
      {idx::kNd + 2, -0.5, "n_d"},          {idx::kNd, kNan, "n_d"},
      {idx::kNd + 2, -1.01, "n_d"},         {idx::kGain, -0.01, "admittance_gain"},
      {idx::kGain, 1.5, "admittance_gain"}, {idx::kGain, kNan, "admittance_gain"},
  };
  for (const Case& k : cases) {
    CommandPacket out = c;
    out.sequence = 1;  // must stay untouched by a refused decode
    const DecodeResult r = decode(with_field(c, k.field, k.value), out);
    EXPECT_EQ(r.reason, Reject::kValue) << k.names << " = " << k.value;
    EXPECT_NE(std::string(r.detail).find(k.names), std::string::npos) << r.detail;
    EXPECT_EQ(out.sequence, 1u);
  }
  // A zero n_d is pure motion control, and accepted.
  CommandPacket motion = c;
  motion.n_d[2] = 0.0;
  CommandPacket out;
  EXPECT_TRUE(decode(encoded(motion), out));
}

TEST(SlavePacket, RefusesBadStateValues) {
  const StatePacket s = sample_state();
  struct Case {
    std::size_t field;
    double value;
    const char* names;
  };
  const Case cases[] = {
      {idx::kAck, 0.25, "command_sequence"}, {idx::kTSlave, kNan, "t_slave"},
      {idx::kPosition, kNan, "position"},    {idx::kPosition + 1, -10.5, "position"},
      {idx::kVelocity + 2, kInf, "velocity"}, {idx::kForce, 2000.0, "force"},
      {idx::kForce + 1, kNan, "force"},      {idx::kStatus, 64.0, "status"},
      {idx::kStatus, 1.5, "status"},         {idx::kStateMode, 3.0, "mode"},
  };
  for (const Case& k : cases) {
    const DecodeResult r = decode_bytes<StatePacket>(with_field(s, k.field, k.value));
    EXPECT_EQ(r.reason, Reject::kValue) << k.names << " = " << k.value;
    EXPECT_NE(std::string(r.detail).find(k.names), std::string::npos) << r.detail;
  }
}

// Packets written by another implementation (Python's struct and zlib.crc32,
// as a Simulink model's MATLAB Function block would compute it) decode.
std::vector<std::byte> corpus_file(const char* name) {
  const std::string path = std::string(VFIX_SLAVE_CORPUS_DIR) + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  EXPECT_NE(f, nullptr) << path;
  std::vector<std::byte> out(1024);
  const std::size_t n = f != nullptr ? std::fread(out.data(), 1, out.size(), f) : 0;
  if (f != nullptr) std::fclose(f);
  out.resize(n);
  return out;
}

TEST(SlavePacket, DecodesPacketsMadeWithZlib) {
  CommandPacket c;
  ASSERT_TRUE(decode(corpus_file("command-admittance.bin"), c));
  EXPECT_EQ(c.sequence, 7u);
  EXPECT_EQ(c.mode, Mode::kAdmittance);
  EXPECT_EQ(c.x_des[1], -0.02);
  EXPECT_EQ(c.f_des, 0.7);
  StatePacket s;
  ASSERT_TRUE(decode(corpus_file("state-contact.bin"), s));
  EXPECT_EQ(s.command_sequence, 7u);
  EXPECT_EQ(s.force[2], 0.69);
  EXPECT_EQ(s.status, kStatusEnabled | kStatusHomed | kStatusCommandValid);
  EXPECT_EQ(decode(corpus_file("state-bad-checksum.bin"), s).reason, Reject::kChecksum);
  EXPECT_EQ(decode(corpus_file("state-nan-force.bin"), s).reason, Reject::kValue);
  EXPECT_EQ(decode(corpus_file("command-not-unit-nd.bin"), c).reason, Reject::kValue);
}

TEST(SlavePacket, SequenceOrderWraps) {
  EXPECT_TRUE(sequence_after(1, 0));
  EXPECT_FALSE(sequence_after(0, 0));
  EXPECT_FALSE(sequence_after(0, 1));
  EXPECT_TRUE(sequence_after(0, 0xFFFFFFFFu));   // the wrap
  EXPECT_TRUE(sequence_after(5, 0xFFFFFFF0u));
  EXPECT_FALSE(sequence_after(0xFFFFFFF0u, 5));
  EXPECT_FALSE(sequence_after(0x80000000u, 0));  // half way round: not after
  EXPECT_TRUE(sequence_after(0x7FFFFFFFu, 0));
}

TEST(SlavePacket, CodecIsNoexcept) {
  PacketBytes b;
  CommandPacket c;
  StatePacket s;
  static_assert(noexcept(encode(c, b)));
  static_assert(noexcept(encode(s, b)));
  static_assert(noexcept(decode(std::span<const std::byte>(b), c)));
  static_assert(noexcept(decode(std::span<const std::byte>(b), s)));
  static_assert(noexcept(crc32(std::span<const std::byte>(b))));
  SUCCEED();
}

}  // namespace
}  // namespace vfix::devio::slave
