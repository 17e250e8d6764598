// The attacks of issue 17 against dvrk_mtm, each shown to fail: a second
// sender of forged measured_cp (the hijack), a stale emulator on another
// port, far-future Timestamps in the stream, and the refusal of a
// measured_cp without a Timestamp. The flood is in loop_attacks_test.cpp
// (it needs the engine's own loop). Nothing here asserts timing: waits are
// for counts, and the far-future case runs the emulator and the plugin in
// lock step on an engine clock of the test's own.
#include "mtm_rig.hpp"

#include "devio/streamer_json_writer.hpp"
#include "../../support/wait.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

namespace vfix::mtmtest {
namespace {

using devio::CartesianImpedance;
using test::wait_until;

constexpr uint32_t kLoopback = 0x7f000001u;

std::string endpoint(uint16_t port) { return "127.0.0.1:" + std::to_string(port); }

// The engine's view of a spring at p0: the element, with the force the
// engine would render from the pose it was told (saturated at 5 N). A
// forged pose 5 cm off would make that force 7.5 N: no longer the exact
// element, so the plugin would fall back to streaming it.
struct Spring {
  vfix_vf_element el;
  CartesianImpedance ci;
  Vec3 p0;
  vfix_device_command operator()(const vfix_device_state& s) const {
    Vec3 f = -150.0 * (as_vec3(s.p_WT) - p0);
    if (f.norm() > 5.0) f *= 5.0 / f.norm();
    return servo_ci({el}, f);
  }
};
Spring spring(const Vec3& p0) {
  Spring s{spring_at(p0, 150), {}, p0};
  s.ci = devio::impedance_from_element(s.el);
  return s;
}

TEST(DvrkMtmAttacks, ASecondSenderOfForgedPosesIsRefusedAndTheArmStaysCommanded) {
  LogCapture log;
  Rig rig({}, nullptr, 0, &log);
  rig.start();
  const Spring k = spring(rig.emu().position());
  ASSERT_TRUE(rig.until_impedance(k.ci, 3.0, k));
  rig.emu().reset_max_force();
  const uint64_t ci_before = rig.emu().counters().servo_ci;

  // Another process of this host: the arm's pose moved 5 cm, a Timestamp
  // 1000 s ahead, at the streamer's rate, from a port of its own.
  std::string error;
  ASSERT_TRUE(rig.emu().start_hijack(Vec3(0, 0, -0.05), error)) << error;
  const uint16_t forger = rig.emu().hijack_local().port;
  bool forged_seen = false;
  ASSERT_TRUE(rig.loop(20.0, [&](const vfix_device_state& s) {
    forged_seen = forged_seen || (as_vec3(s.p_WT) - rig.emu().position()).norm() > 0.01;
    return rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER] >= 1000;
  }, k));
  const uint64_t forged_sent = rig.emu().counters().hijack_sent;
  // The resends of the element (every 20 ms) keep reaching the real arm.
  ASSERT_TRUE(rig.loop(5.0, [&](const vfix_device_state&) {
    return rig.emu().counters().servo_ci >= ci_before + 10;
  }, k));
  rig.emu().stop_hijack();

  const vfix_device_link_stats st = rig.stats();
  const emulate::MtmEmulatorCounters c = rig.emu().counters();
  EXPECT_FALSE(forged_seen) << "the forged pose reached the engine";
  EXPECT_EQ(c.hijack_received, 0u) << "vfix answered the forger";
  EXPECT_TRUE(rig.emu().impedance() == k.ci) << "the arm's impedance changed";
  EXPECT_EQ(st.fallbacks, 0u) << "the engine's force followed a forged pose";
  EXPECT_LE(rig.emu().max_applied_force(), 0.5) << "the force on the arm changed";
  EXPECT_GE(st.rejected[VFIX_REJECT_FOREIGN_SENDER], 1000u);
  EXPECT_LE(st.rejected[VFIX_REJECT_FOREIGN_SENDER], c.hijack_sent);
  // Nothing was taken from the forger: the only stale ones are the
  // streamer's own re-sends (read after the stats, so at least as many).
  EXPECT_LE(st.rejected[VFIX_REJECT_SEQUENCE], c.resent) << "a sample was refused as stale";
  simtest::record("forged_sent", static_cast<double>(forged_sent));
  simtest::record("max_force_on_arm_N", rig.emu().max_applied_force());
  simtest::record("foreign_refused", static_cast<double>(st.rejected[VFIX_REJECT_FOREIGN_SENDER]));
  // Told once, naming both ends.
  const auto lines = log.find("a second streamer at " + endpoint(forger));
  ASSERT_EQ(lines.size(), 1u) << log.all();
  EXPECT_NE(lines[0].find("pinned to the streamer at " + endpoint(rig.emu().local().port)),
            std::string::npos)
      << lines[0];
}

// What a stock pedal streamer sends (golden button_pressed.dgram).
std::string stock_button() {
  char buf[64];
  return std::string(buf, devio::write_button("Button", std::span<char>(buf, sizeof buf)));
}

// A pedal streamer (write-events only) on another port of the same host:
// its events are taken (they change no pedal: {"Button":null} says none),
// never replied to, and never the arm's state.
TEST(DvrkMtmAttacks, APedalStreamerOnAnotherPortIsTakenButNeverTheArm) {
  LogCapture log;
  Rig rig({}, nullptr, 0, &log);
  rig.start();
  devio::UdpLink pedals;
  std::string error;
  ASSERT_TRUE(pedals.open(devio::Endpoint{kLoopback, 0}, false, error)) << error;
  const std::string press = stock_button();
  ASSERT_TRUE(rig.loop(5.0, [&](const vfix_device_state&) {
    pedals.send_to(devio::Endpoint{kLoopback, rig.port()},
                   std::as_bytes(std::span<const char>(press.data(), press.size())));
    return !log.find("stock button events carry no press or release").empty();
  }));
  EXPECT_EQ(rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER], 0u);
  EXPECT_EQ(rig.last().buttons, 0u);
  // A datagram with the arm's state from it is a second streamer's.
  devio::PoseMessage pose;
  pose.p[0] = 0.2;
  pose.valid = true;
  pose.timestamp = 1e5;
  char buf[devio::kMaxDatagram + 1];
  const std::size_t n = devio::write_measured_cp(pose, "MTMR", "MTMR_base", std::span<char>(buf, sizeof buf));
  bool moved = false;
  ASSERT_TRUE(rig.loop(5.0, [&](const vfix_device_state& s) {
    pedals.send_to(devio::Endpoint{kLoopback, rig.port()}, std::as_bytes(std::span<const char>(buf, n)));
    moved = moved || std::fabs(s.p_WT[0] - 0.2) < 1e-6;
    return rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER] >= 5;
  }));
  EXPECT_FALSE(moved);
  std::array<std::byte, 1100> in{};
  std::size_t got = 0;
  EXPECT_EQ(pedals.receive(in, got), devio::UdpLink::Received::kNothing) << "vfix replied to the pedals";
  EXPECT_EQ(log.find("a second streamer at " + endpoint(pedals.local().port)).size(), 1u) << log.all();
}

TEST(DvrkMtmAttacks, PedalEventsFromOtherPortsAreRefusedWhenTheScriptSaysSo) {
  LogCapture log;
  Rig rig({}, [](simtest::Values& v) { v.set("pedal_streamers", 0.0); }, 0, &log);
  rig.start();
  devio::UdpLink pedals;
  std::string error;
  ASSERT_TRUE(pedals.open(devio::Endpoint{kLoopback, 0}, false, error)) << error;
  const std::string press = stock_button();
  ASSERT_TRUE(rig.loop(5.0, [&](const vfix_device_state&) {
    pedals.send_to(devio::Endpoint{kLoopback, rig.port()},
                   std::as_bytes(std::span<const char>(press.data(), press.size())));
    return rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER] >= 20;
  }));
  // Refused before they were read: no button event reached the link.
  EXPECT_TRUE(log.find("stock button events carry no press or release").empty()) << log.all();
  // The arm's own streamer's still do.
  rig.emu().press("coag", true);
  EXPECT_TRUE(rig.loop(5.0, [&](const vfix_device_state&) {
    return !log.find("stock button events carry no press or release").empty();
  }));
  EXPECT_EQ(rig.last().buttons, 0u);
}

// Two streamers of the arm when the session starts: a pin learnt from the
// first speaker would be a guess, so configure refuses, naming both.
TEST(DvrkMtmAttacks, AStaleEmulatorBesideTheIntendedOneIsRefusedAtConfigure) {
  const uint16_t port = free_port();
  emulate::MtmEmulatorOptions so;
  so.destination = devio::Endpoint{kLoopback, port};
  emulate::MtmEmulator stale(so);
  std::string error;
  ASSERT_TRUE(stale.open(error)) << error;
  stale.start();
  Rig rig({}, nullptr, port);
  std::string why;
  ASSERT_NE(rig.configure(&why), 0);
  EXPECT_NE(why.find("two streamers send measured_cp"), std::string::npos) << why;
  EXPECT_NE(why.find(endpoint(stale.local().port)), std::string::npos) << why;
  EXPECT_NE(why.find(endpoint(rig.emu().local().port)), std::string::npos) << why;
  EXPECT_NE(why.find("host_port"), std::string::npos) << why;
  EXPECT_EQ(stale.counters().received, 0u);
  EXPECT_EQ(rig.emu().counters().received, 0u);
  stale.stop();
}

// With host_port naming the intended streamer's port, the stale one is a
// foreign sender from the start: the intended one is commanded, the stale
// one never hears from vfix, and its datagrams are counted and told once.
TEST(DvrkMtmAttacks, HostPortPinsTheIntendedStreamerWhateverSpeaksFirst) {
  const uint16_t port = free_port();
  emulate::MtmEmulatorOptions so;
  so.destination = devio::Endpoint{kLoopback, port};
  emulate::MtmEmulator stale(so);
  std::string error;
  ASSERT_TRUE(stale.open(error)) << error;
  stale.start();  // first: its datagrams are there before the intended one's
  emulate::MtmEmulatorOptions io;
  io.local.port = free_port();
  const uint16_t intended = io.local.port;
  LogCapture log;
  Rig rig(io, [&](simtest::Values& v) { v.set("host_port", static_cast<double>(intended)); }, port, &log);
  rig.start();
  const Spring k = spring(rig.emu().position());
  ASSERT_TRUE(rig.until_impedance(k.ci, 3.0, k));
  ASSERT_TRUE(rig.loop(10.0, [&](const vfix_device_state&) {
    return rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER] >= 300;
  }, k));
  stale.stop();
  simtest::record("stale_refused", static_cast<double>(rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER]));
  EXPECT_GT(rig.emu().counters().servo_ci, 0u);
  EXPECT_EQ(stale.counters().received, 0u) << "vfix commanded the stale emulator";
  EXPECT_TRUE(rig.emu().impedance() == k.ci);
  EXPECT_EQ(log.find("pinned to the streamer at " + endpoint(intended) + " (host_port)").size(), 1u)
      << log.all();
  EXPECT_EQ(log.find("a second streamer at " + endpoint(stale.local().port)).size(), 1u) << log.all();
}

// The stale one comes back after the session began (no host_port): it is
// a second streamer, refused and told; the pinned one stays commanded.
TEST(DvrkMtmAttacks, AStreamerThatAppearsLaterIsASecondStreamer) {
  LogCapture log;
  Rig rig({}, nullptr, 0, &log);
  rig.start();
  const Spring k = spring(rig.emu().position());
  ASSERT_TRUE(rig.until_impedance(k.ci, 3.0, k));
  emulate::MtmEmulatorOptions so;
  so.destination = devio::Endpoint{kLoopback, rig.port()};
  emulate::MtmEmulator late(so);
  std::string error;
  ASSERT_TRUE(late.open(error)) << error;
  late.start();
  ASSERT_TRUE(rig.loop(10.0, [&](const vfix_device_state&) {
    return rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER] >= 300;
  }, k));
  late.stop();
  EXPECT_EQ(late.counters().received, 0u);
  EXPECT_TRUE(rig.emu().impedance() == k.ci);
  EXPECT_EQ(log.find("a second streamer at " + endpoint(late.local().port)).size(), 1u) << log.all();
}

// Silence does not unpin: a streamer that falls silent and another that
// starts elsewhere meanwhile is a second streamer (the watchdog zeroes the
// arm). The next configure (a cleanup, or a recovery) learns the pin afresh.
TEST(DvrkMtmAttacks, SilenceKeepsThePinAndTheNextConfigureLearnsItAfresh) {
  LogCapture log;
  Rig rig({}, nullptr, 0, &log);
  rig.start();
  const Spring k = spring(rig.emu().position());
  ASSERT_TRUE(rig.until_impedance(k.ci, 3.0, k));
  rig.emu().set_silent(true);
  ASSERT_TRUE(rig.loop(5.0, [&](const vfix_device_state&) { return rig.stats().silent_trips >= 1; }, k));
  emulate::MtmEmulatorOptions so;
  so.destination = devio::Endpoint{kLoopback, rig.port()};
  so.start_homed = true;
  emulate::MtmEmulator other(so);
  std::string error;
  ASSERT_TRUE(other.open(error)) << error;
  other.start();
  ASSERT_TRUE(rig.loop(10.0, [&](const vfix_device_state&) {
    return rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER] >= 200;
  }, k));
  EXPECT_EQ(other.counters().received, 0u) << "the silent streamer's successor was followed";
  EXPECT_EQ(log.find("a second streamer at " + endpoint(other.local().port)).size(), 1u) << log.all();
  // A new session: the old streamer gone, the other one is the pin.
  rig.emu().stop();
  ASSERT_EQ(rig.dev().api().deactivate(rig.dev().get()), 0);
  char why[512] = {0};
  ASSERT_EQ(rig.dev().api().cleanup(rig.dev().get(), why, sizeof why), 0) << why;
  ASSERT_EQ(rig.configure(), 0);
  ASSERT_EQ(rig.activate(), 0);
  EXPECT_EQ(log.find("pinned to the streamer at " + endpoint(other.local().port)).size(), 1u) << log.all();
  ASSERT_TRUE(rig.loop(5.0, [&](const vfix_device_state&) { return other.impedance() == k.ci; }, k));
  other.stop();
}

// The plugin and the emulator in lock step: each period the emulator
// sends, the plugin reads at an engine time that moves 1 ms per period
// (and waits, at that time, for that period's sample), then writes. 20
// measured_cp with Timestamps 1e9 and 1e308 go out from the streamer's own
// socket beside the genuine ones. The plugin's watchdog is 1 s so that a
// descheduled test thread cannot trip the one that runs on the steady
// clock; what is checked is stronger: every genuine sample was taken at
// its own period (t_sample == t), so the engine never saw silence.
TEST(DvrkMtmAttacks, FarFutureTimestampsAreRefusedAndTheStreamerIsNeverLockedOut) {
  const uint16_t port = free_port();
  emulate::MtmEmulatorOptions o;
  o.destination = devio::Endpoint{kLoopback, port};
  o.start_homed = true;
  emulate::MtmEmulator emu(o);
  std::string error;
  ASSERT_TRUE(emu.open(error)) << error;
  simtest::Library lib(dvrk_mtm_path());
  simtest::Values v(lib.descriptor());
  v.set("port", static_cast<double>(port)).set("watchdog", 1.0);
  simtest::Device dev(lib, v);
  {
    // configure and activate block on the main thread: the emulator steps
    // meanwhile on a thread of the test's.
    std::atomic<bool> stepping{true};
    std::thread t([&] {
      while (stepping.load()) {
        emu.step();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
    char why[512] = {0};
    const int32_t configured = dev.api().configure(dev.get(), why, sizeof why);
    const int32_t activated = configured == 0 ? dev.api().activate(dev.get(), why, sizeof why) : -1;
    stepping.store(false);
    t.join();
    ASSERT_EQ(configured, 0) << why;
    ASSERT_EQ(activated, 0) << why;
  }
  const Spring k = spring(emu.position());
  vfix_device_state s = simtest::blank_state();
  const auto sequence = [&] {
    vfix_device_link_stats st{};
    st.struct_size = sizeof st;
    dev.api().get_link_stats(dev.get(), &st);
    return st.rejected[VFIX_REJECT_SEQUENCE];
  };
  auto period = [&](int i) {
    const uint64_t resent = emu.counters().resent;
    emu.step();
    const double t = 0.001 * (i + 1);
    // This period's genuine sample, at this engine time (a refused one
    // would leave t_sample behind and the wait would fail). A period the
    // streamer re-sent the last sample (as a stock one does under load)
    // has none: that one must be refused as a repeat instead.
    const bool again = emu.counters().resent > resent;
    const bool fresh = wait_until([&] {
      EXPECT_EQ(dev.read(t, s), VFIX_RW_OK);
      return again ? sequence() == emu.counters().resent : s.t_sample == t;
    }, 5.0);
    dev.write(t, k(s));
    return fresh;
  };
  int i = 0;
  for (; i < 200; ++i) ASSERT_TRUE(period(i)) << "period " << i;
  ASSERT_TRUE(emu.impedance() == k.ci);
  emu.far_future_next(20);
  bool forged_seen = false;
  for (; i < 600; ++i) {
    ASSERT_TRUE(period(i)) << "period " << i << ": a genuine sample was refused";
    forged_seen = forged_seen || (as_vec3(s.p_WT) - emu.position()).norm() > 0.01;
  }
  vfix_device_link_stats st{};
  st.struct_size = sizeof st;
  ASSERT_EQ(dev.api().get_link_stats(dev.get(), &st), 0);
  EXPECT_EQ(emu.counters().far_future_sent, 20u);
  EXPECT_EQ(st.rejected[VFIX_REJECT_VALUE], 20u) << "each far-future one refused, nothing else";
  // Every stale one is a re-send of the streamer's, and every re-send one.
  EXPECT_EQ(st.rejected[VFIX_REJECT_SEQUENCE], emu.counters().resent) << "a genuine sample was refused as stale";
  simtest::record("resent", static_cast<double>(emu.counters().resent));
  EXPECT_EQ(st.silent_trips, 0u);
  EXPECT_FALSE(forged_seen);
  EXPECT_TRUE(emu.impedance() == k.ci);
  simtest::record("far_future_refused", static_cast<double>(st.rejected[VFIX_REJECT_VALUE]));
}

// The plugin facing a raw socket that plays the streamer: the test writes
// each measured_cp itself (its Timestamp, its pose) and reads at engine
// times of its own.
class RawStreamer {
 public:
  RawStreamer() : lib_(dvrk_mtm_path()), values_(lib_.descriptor()) {
    port_ = free_port();
    values_.set("port", static_cast<double>(port_)).set("connect_timeout", 5.0);
    dev_ = std::make_unique<simtest::Device>(lib_, values_);
    std::string error;
    EXPECT_TRUE(link_.open(devio::Endpoint{kLoopback, 0}, false, error)) << error;
  }
  // configure, while `first` goes out every 5 ms (it pins the link).
  int32_t configure(double first_stamp, double x) {
    std::atomic<bool> done{false};
    std::thread t([&] {
      while (!done.load()) {
        send_cp(first_stamp, x);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
    char why[512] = {0};
    const int32_t r = dev_->api().configure(dev_->get(), why, sizeof why);
    done.store(true);
    t.join();
    EXPECT_EQ(r, 0) << why;
    // What was still on its way.
    for (int i = 0; i < 10; ++i) dev_->read(0.0, s_);
    return r;
  }
  void send(const std::string& text) {
    ASSERT_TRUE(link_.send_to(devio::Endpoint{kLoopback, port_},
                              std::as_bytes(std::span<const char>(text.data(), text.size()))));
  }
  void send_cp(double stamp, double x) {
    devio::PoseMessage pose;
    pose.p[0] = x;
    pose.valid = true;
    pose.timestamp = stamp;
    char buf[devio::kMaxDatagram + 1];
    const std::size_t n = devio::write_measured_cp(pose, "MTMR", "MTMR_base", std::span<char>(buf, sizeof buf));
    send(std::string(buf, n));
  }
  // read(t) until `done` holds (a few seconds at most).
  bool read_until(double t, const std::function<bool(const vfix_device_state&)>& done) {
    return wait_until([&] {
      EXPECT_EQ(dev_->read(t, s_), VFIX_RW_OK);
      return done(s_);
    }, 5.0);
  }
  vfix_device_link_stats stats() const {
    vfix_device_link_stats st{};
    st.struct_size = sizeof st;
    EXPECT_EQ(dev_->api().get_link_stats(dev_->get(), &st), 0);
    return st;
  }
  const vfix_device_state& state() const { return s_; }

 private:
  simtest::Library lib_;
  simtest::Values values_;
  uint16_t port_ = 0;
  std::unique_ptr<simtest::Device> dev_;
  devio::UdpLink link_;
  vfix_device_state s_ = simtest::blank_state();
};

// If an implausible sample did get in (here the session's very first one,
// 1e9 s ahead, with nothing to judge it by), the real ones behind it are
// refused as stale only until kRebaseAfter of them agree among themselves:
// the third is taken, and the link follows the streamer's clock again.
TEST(DvrkMtmAttacks, AnOutlierThatGotInHoldsTheStreamBackForTwoSamples) {
  RawStreamer r;
  ASSERT_EQ(r.configure(1e9, 0.3), 0);
  ASSERT_EQ(r.state().p_WT[0], 0.3);
  const uint64_t before = r.stats().rejected[VFIX_REJECT_SEQUENCE];
  r.send_cp(10.001, 0.001);
  ASSERT_TRUE(r.read_until(0.001, [&](const vfix_device_state&) {
    return r.stats().rejected[VFIX_REJECT_SEQUENCE] == before + 1;
  }));
  r.send_cp(10.002, 0.002);
  ASSERT_TRUE(r.read_until(0.002, [&](const vfix_device_state&) {
    return r.stats().rejected[VFIX_REJECT_SEQUENCE] == before + 2;
  }));
  EXPECT_EQ(r.state().p_WT[0], 0.3);
  r.send_cp(10.003, 0.003);
  ASSERT_TRUE(r.read_until(0.003, [](const vfix_device_state& s) { return s.p_WT[0] == 0.003; }));
  r.send_cp(10.004, 0.004);
  ASSERT_TRUE(r.read_until(0.004, [](const vfix_device_state& s) { return s.p_WT[0] == 0.004; }));
  EXPECT_EQ(r.stats().rejected[VFIX_REJECT_SEQUENCE], before + 2);
  EXPECT_EQ(r.stats().rejected[VFIX_REJECT_VALUE], 0u);
}

// The streamer re-sends an unchanged sample under load: a repeat, refused
// and counted as a stale sequence, and it never starts a rebase.
TEST(DvrkMtmAttacks, RepeatsAreCountedAndNeverRebase) {
  RawStreamer r;
  ASSERT_EQ(r.configure(5.0, 0.0), 0);
  r.send_cp(5.001, 0.001);
  ASSERT_TRUE(r.read_until(0.001, [](const vfix_device_state& s) { return s.p_WT[0] == 0.001; }));
  const uint64_t before = r.stats().rejected[VFIX_REJECT_SEQUENCE];
  for (int i = 0; i < 5; ++i) r.send_cp(5.001, 0.5);  // the same Timestamp, another pose
  ASSERT_TRUE(r.read_until(0.002, [&](const vfix_device_state&) {
    return r.stats().rejected[VFIX_REJECT_SEQUENCE] == before + 5;
  }));
  EXPECT_EQ(r.state().p_WT[0], 0.001);
}

// A Timestamp 2 s ahead of the streamer's clock (beyond the 1 s bound) is
// refused; one 0.5 s ahead is within it.
TEST(DvrkMtmAttacks, AJumpBeyondMaxTimestampJumpIsRefused) {
  RawStreamer r;
  ASSERT_EQ(r.configure(100.0, 0.0), 0);
  r.send_cp(102.0, 0.2);
  ASSERT_TRUE(r.read_until(0.001, [&](const vfix_device_state&) {
    return r.stats().rejected[VFIX_REJECT_VALUE] == 1;
  }));
  EXPECT_EQ(r.state().p_WT[0], 0.0);
  r.send_cp(100.5, 0.05);
  ASSERT_TRUE(r.read_until(0.002, [](const vfix_device_state& s) { return s.p_WT[0] == 0.05; }));
}

TEST(DvrkMtmAttacks, AMeasuredCpWithoutATimestampIsRefused) {
  RawStreamer r;
  ASSERT_EQ(r.configure(1.0, 0.0), 0);
  const uint64_t before = r.stats().rejected[VFIX_REJECT_MALFORMED];
  r.send(R"({"measured_cp":{"AutomaticTimestamp":false,"MovingFrame":"MTMR","Position":{"Rotation":)"
         R"([[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]],"Translation":[0.1,0.0,0.0]},)"
         R"("ReferenceFrame":"MTMR_base","Valid":true}})");
  ASSERT_TRUE(r.read_until(0.001, [&](const vfix_device_state&) {
    return r.stats().rejected[VFIX_REJECT_MALFORMED] == before + 1;
  }));
  EXPECT_EQ(r.state().p_WT[0], 0.0);
}

}  // namespace
}  // namespace vfix::mtmtest
