// The dVRK's own datagrams (golden/dvrk-wire) at the link: each sent to
// the dvrk_mtm plugin from a raw socket, as a stock streamer would, and
// counted for what it is; and the emulator's datagrams byte-equal to them.
#include "mtm_rig.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace vfix::mtmtest {
namespace {

constexpr uint32_t kGoldenHost = 0x7f000001u;
const std::filesystem::path kGoldenDir = VFIX_DVRK_WIRE_DIR;

std::string golden(const std::string& name) {
  std::ifstream in(kGoldenDir / name, std::ios::binary);
  EXPECT_TRUE(in.good()) << name;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void send_golden(devio::UdpLink& from, uint16_t port, const std::string& d) {
  ASSERT_TRUE(from.send_to(devio::Endpoint{kGoldenHost, port}, std::as_bytes(std::span<const char>(d.data(), d.size()))));
}

uint64_t counted(const vfix_device_link_stats& s) {
  uint64_t n = s.received;
  for (uint64_t r : s.rejected) n += r;
  return n;
}

TEST(DvrkMtmGolden, EveryDatagramOfTheDvrkReachesTheLinkAsWhatItIs) {
  const uint16_t port = free_port();
  devio::UdpLink raw;
  std::string error;
  ASSERT_TRUE(raw.open(devio::Endpoint{kGoldenHost, 0}, false, error)) << error;
  simtest::Library lib(dvrk_mtm_path());
  simtest::Values values(lib.descriptor());
  values.set("port", static_cast<double>(port));
  // The files' Timestamps run from 19.7 to 24 s and go out within
  // milliseconds: their lead on this clock grows by 4.3 s, beyond the
  // default max_timestamp_jump (1 s) that would refuse 24 s as kValue.
  values.set("max_timestamp_jump", 100.0);
  LogCapture log;
  simtest::Device dev(lib, values, log.host());

  // configure waits for a measured_cp: cp.dgram (19.7 s) until it is done.
  std::atomic<bool> configured{false};
  std::thread feeder([&] {
    const std::string cp = golden("cp.dgram");
    while (!configured.load()) {
      raw.send_to(devio::Endpoint{kGoldenHost, port}, std::as_bytes(std::span<const char>(cp.data(), cp.size())));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  char why[512] = {0};
  const int32_t r = dev.api().configure(dev.get(), why, sizeof why);
  configured.store(true);
  feeder.join();
  ASSERT_EQ(r, 0) << why;
  vfix_device_state s = simtest::blank_state();
  // The feeder's copies of cp.dgram: taken once, every other one a repeat.
  const auto read_until_quiet = [&] {
    uint64_t last = ~0ull;
    for (int i = 0; i < 200; ++i) {
      EXPECT_EQ(dev.read(0.001 * i, s), VFIX_RW_OK);
      vfix_device_link_stats st{};
      st.struct_size = sizeof st;
      dev.api().get_link_stats(dev.get(), &st);
      if (counted(st) == last && i > 20) return st;
      last = counted(st);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    vfix_device_link_stats st{};
    st.struct_size = sizeof st;
    dev.api().get_link_stats(dev.get(), &st);
    return st;
  };
  const vfix_device_link_stats before = read_until_quiet();
  EXPECT_EQ(before.received, 1u);
  for (int k = 0; k < VFIX_REJECT_COUNT; ++k) {
    if (k == VFIX_REJECT_SEQUENCE) continue;
    EXPECT_EQ(before.rejected[k], 0u) << "reason " << k;
  }

  // In Timestamp order, then the rest (no Timestamp the link judges).
  struct Case {
    const char* file;
    int reject;  // VFIX_REJECT_* or -1: accepted
  };
  const std::vector<Case> cases = {
      {"cp_identity.dgram", -1},                     // 20 s: taken
      {"cp_nan.dgram", VFIX_REJECT_VALUE},           // 21 s: null for NaN
      {"cp_inf.dgram", VFIX_REJECT_VALUE},           // 22 s: 1e+9999
      {"cp_invalid.dgram", -1},                      // 23 s: Valid false, no pose, no refusal
      {"cp_denormal.dgram", -1},                     // 24 s: taken
      {"cp_denormal.dgram", VFIX_REJECT_SEQUENCE},   // the streamer's re-send
      {"cv.dgram", -1},
      {"cv_invalid.dgram", -1},
      {"os_disabled_busy.dgram", -1},
      {"os_enabled.dgram", -1},
      {"button_pressed.dgram", -1},
      {"button_released.dgram", -1},
      // What clients send, if a streamer sent it: unknown keys, accepted.
      {"mtsStdString.dgram", -1},
      {"prmForceCartesianSet.dgram", -1},
      {"prmPositionCartesianSet.dgram", -1},
      {"prmCartesianImpedance.dgram", -1},
      // Last: the arm in FAULT faults the device (the SDK's glue).
      {"os_fault.dgram", -1},
  };
  uint64_t want_received = before.received;
  uint64_t want_rejected[VFIX_REJECT_COUNT];
  for (int k = 0; k < VFIX_REJECT_COUNT; ++k) want_rejected[k] = before.rejected[k];
  for (const Case& c : cases) {
    send_golden(raw, port, golden(c.file));
    // One at a time, so that each is judged in this order.
    if (c.reject < 0)
      ++want_received;
    else
      ++want_rejected[c.reject];
    vfix_device_link_stats st{};
    const bool fault = std::string(c.file) == "os_fault.dgram";
    for (int i = 0; i < 2000; ++i) {
      const int32_t rw = dev.read(1.0 + 0.001 * i, s);
      if (fault && rw == VFIX_RW_FAULT) {
        EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_FAULT));
      } else {
        EXPECT_EQ(rw, VFIX_RW_OK) << c.file;
      }
      st.struct_size = sizeof st;
      dev.api().get_link_stats(dev.get(), &st);
      if (counted(st) >= want_received + [&] {
            uint64_t n = 0;
            for (uint64_t x : want_rejected) n += x;
            return n;
          }())
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    EXPECT_EQ(st.received, want_received) << c.file;
    for (int k = 0; k < VFIX_REJECT_COUNT; ++k) EXPECT_EQ(st.rejected[k], want_rejected[k]) << c.file << " reason " << k;
    if (std::string(c.file) == "cp_identity.dgram" || std::string(c.file) == "cp_invalid.dgram") {
      // cp_invalid carries no pose: the identity one's stays.
      EXPECT_EQ(s.p_WT[1], 1.0) << c.file;
      EXPECT_EQ(s.p_WT[2], -2.0) << c.file;
    }
    if (std::string(c.file) == "cp_denormal.dgram") {
      EXPECT_EQ(s.p_WT[1], -0.36449897370403511);
      EXPECT_LT(std::fabs(s.p_WT[2]), 1e-300);
    }
    if (std::string(c.file) == "os_enabled.dgram") {
      EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_ENABLED));
      EXPECT_EQ(s.is_homed, 1u);
      EXPECT_EQ(s.is_busy, 0u);
    }
    if (std::string(c.file) == "os_disabled_busy.dgram") {
      EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_DISABLED));
      EXPECT_EQ(s.is_busy, 1u);
    }
  }
  EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_FAULT));
  EXPECT_EQ(s.v_WT_W[2], 0.029999999999999999) << "cv_invalid must not replace cv";
  EXPECT_EQ(s.buttons, 0u) << "a {\"Button\":null} cannot say which pedal, or whether down or up";
  EXPECT_EQ(log.find("stock button events carry no press or release").size(), 1u) << log.all();
  EXPECT_EQ(log.find("pedal_link: \"ros\"").size(), 1u) << log.all();
}

// The emulator's own datagrams, byte for byte those of the dVRK.
TEST(DvrkMtmGolden, TheEmulatorSendsTheDvrksBytes) {
  devio::UdpLink raw;
  std::string error;
  ASSERT_TRUE(raw.open(devio::Endpoint{kGoldenHost, 0}, false, error)) << error;
  emulate::MtmEmulatorOptions o;
  o.destination = raw.local();
  o.start_homed = true;  // ENABLED, homed, not busy: os_enabled.dgram
  emulate::MtmEmulator emu(o);
  ASSERT_TRUE(emu.open(error)) << error;
  emu.start();
  bool os = false, button = false, cp = false;
  bool pressed = false;
  std::string first_os;
  for (int i = 0; i < 5000 && !(os && button && cp); ++i) {
    if (i == 50 && !pressed) {
      pressed = true;
      emu.press("coag", true);
    }
    std::array<std::byte, devio::kMaxDatagram + 1> in{};
    std::size_t n = 0;
    if (raw.receive(in, n) != devio::UdpLink::Received::kDatagram) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    const std::string d(reinterpret_cast<const char*>(in.data()), n);
    if (d.rfind("{\"operating_state\"", 0) == 0) {
      EXPECT_EQ(d, golden("os_enabled.dgram"));
      os = true;
    } else if (d.rfind("{\"Button\"", 0) == 0) {
      EXPECT_EQ(d, golden("button_pressed.dgram"));
      button = true;
    } else if (d.rfind("{\"measured_cp\"", 0) == 0) {
      // The emulator's arm is where it is: the shape is cp_identity's
      // (identity rotation), numbers in cisst's format, FastWriter's '\n'.
      EXPECT_EQ(d.back(), '\n');
      EXPECT_NE(d.find(R"("Rotation":[[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]])"), std::string::npos) << d;
      cp = true;
    }
  }
  emu.stop();
  EXPECT_TRUE(os && button && cp);
}

}  // namespace
}  // namespace vfix::mtmtest
