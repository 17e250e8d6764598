// The dvrk_mtm plugin against the MTM emulator on loopback (as strict as a
// stock streamer): activation waiting for the operator at the dVRK
// console, the element as servo_ci, the force-stream fallback, zero force
// on every stop, and both watchdogs.
#include "mtm_rig.hpp"

#include "devio/streamer_json_writer.hpp"

#include <gtest/gtest.h>

namespace vfix::mtmtest {
namespace {

using devio::CartesianImpedance;
using devio::OperatingState;

TEST(DvrkMtm, InactiveReadsTheArmAndSendsNoCommand) {
  Rig rig(RigArm({}, false));
  std::string why;
  ASSERT_EQ(rig.configure(&why), 0) << why;
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state& s) {
    return (s.valid & VFIX_MEASURED_CP) != 0 && (s.valid & VFIX_MEASURED_CV) != 0 && rig.now() > 0.2;
  }));
  const vfix_device_state& s = rig.last();
  EXPECT_NEAR((as_vec3(s.p_WT) - rig.emu().position()).norm(), 0.0, 0.01);
  EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_DISABLED));
  EXPECT_EQ(s.is_homed, 0u);
  // Writes are refused while inactive (the glue), and nothing went out.
  EXPECT_EQ(rig.dev().write(rig.now(), servo_ci({spring_at(Vec3::Zero(), 100)}, Vec3::Zero())),
            VFIX_RW_ERROR);
  const auto c = rig.emu().counters();
  EXPECT_EQ(c.state_commands, 0u);
  EXPECT_EQ(c.servo_ci, 0u);
  EXPECT_EQ(c.received, 0u);
  const vfix_device_link_stats st = rig.stats();
  EXPECT_GT(st.received, 10u);
  EXPECT_EQ(st.sent, 0u);
  vfix_device_info info = rig.dev().info();
  EXPECT_EQ(info.command_modes, static_cast<uint32_t>(VFIX_CMD_SERVO_CI | VFIX_CMD_SERVO_CF));
  EXPECT_DOUBLE_EQ(info.max_force, 5.0);
  EXPECT_DOUBLE_EQ(info.watchdog, 0.030);
}

TEST(DvrkMtm, ConfigureNamesTheStreamerWhenNothingArrives) {
  simtest::Library lib(dvrk_mtm_path());
  simtest::Values v(lib.descriptor());
  const uint16_t port = free_port();
  v.set("port", static_cast<double>(port)).set("connect_timeout", 0.1);
  simtest::Device dev(lib, v);
  char error[512] = {0};
  EXPECT_NE(dev.api().configure(dev.get(), error, sizeof error), 0);
  const std::string why = error;
  EXPECT_NE(why.find("no measured_cp"), std::string::npos) << why;
  EXPECT_NE(why.find("127.0.0.1:" + std::to_string(port)), std::string::npos) << why;
  // The dVRK renamed the arm's interface in 2020: a config naming "Robot"
  // connects nothing and streams nothing.
  EXPECT_NE(why.find("connects it to the arm's \"Arm\" interface (dVRK 2.0 and later; \"Robot\" before 2020)"),
            std::string::npos)
      << why;
}

TEST(DvrkMtm, NetworkNeedsTheScriptToNameTheListenAddress) {
  simtest::Library lib(dvrk_mtm_path());
  simtest::Values v(lib.descriptor());
  v.set("host", std::string("192.168.7.20"));
  char error[512] = {0};
  EXPECT_EQ(lib.factory().create_plugin(&lib.factory(), 0, nullptr, v.data(), error, sizeof error),
            nullptr);
  EXPECT_NE(std::string(error).find("listen"), std::string::npos) << error;
}

// Every text choice is refused when the device is created, which is what
// `vfix check` does (it configures nothing): a script check passes names
// values the links can use.
TEST(DvrkMtm, EveryTextChoiceIsCheckedWhenCreated) {
  simtest::Library lib(dvrk_mtm_path());
  const std::pair<const char*, const char*> bad[] = {
      {"host", "mtm.lab"},          {"listen", "here"},          {"force_link", "udp"},
      {"enable_link", "pedal"},     {"pedal_link", "console"},   {"ros_console", "my console"},
      {"ros_footpedals", "pedals!"}, {"arm", "MTM R"},            {"arm", ""},
      {"ros_node", "vfix node"},    {"ros_master", "127.0.0.1:11311"}};
  for (const auto& [name, value] : bad) {
    simtest::Values v(lib.descriptor());
    v.set(name, std::string(value));
    char error[512] = {0};
    void* inst =
        lib.factory().create_plugin(&lib.factory(), 0, nullptr, v.data(), error, sizeof error);
    EXPECT_EQ(inst, nullptr) << name << " = '" << value << "' was taken";
    if (inst != nullptr) lib.factory().destroy_plugin(&lib.factory(), 0, inst);
    const std::string why = error;
    EXPECT_NE(why.find(std::string("dvrk_mtm: ") + name + ":"), std::string::npos) << why;
    if (*value != '\0') {
      EXPECT_NE(why.find(value), std::string::npos) << why;
    }
  }
}

// A stock streamer cannot carry state_command: activate sends none, says
// once what it waits for, and times out naming the console step and ROS.
TEST(DvrkMtm, ActivateWaitsForTheConsoleAndSaysSoWhenItTimesOut) {
  LogCapture log;
  Rig rig(RigArm({}, false), [](simtest::Values& v) { v.set("enable_timeout", 0.5); }, 0, &log);
  std::string why;
  ASSERT_EQ(rig.configure(&why), 0) << why;
  EXPECT_NE(rig.activate(&why), 0);
  EXPECT_EQ(why,
            "dvrk_mtm: cannot activate MTMR: still DISABLED, not homed after 0.5 s: press Power On, then "
            "Home, in the dVRK console; a stock sawSocketStreamer cannot carry state_command (cisst reads "
            "no JSON into a std::string: the arm gets ''), so vfix can enable it only over ROS 1 "
            "(enable_link: \"ros\")");
  const auto waiting = log.find("waiting up to 0.5 s for the operator to press Power On, then Home, in the dVRK console");
  EXPECT_EQ(waiting.size(), 1u) << log.all();
  const emulate::MtmEmulatorCounters c = rig.emu().counters();
  EXPECT_EQ(c.state_commands, 0u) << "vfix sent state_command over the streamer";
  EXPECT_EQ(c.received, 0u);
  EXPECT_EQ(rig.emu().operating_state().state, OperatingState::kDisabled);
}

TEST(DvrkMtm, ActivateSucceedsWhenTheOperatorHomesAtTheConsoleMeanwhile) {
  emulate::MtmEmulatorOptions o;
  o.homing_time = 0.2;
  Rig rig(RigArm(o, false), [](simtest::Values& v) { v.set("enable_timeout", 10.0); });
  std::string why;
  ASSERT_EQ(rig.configure(&why), 0) << why;
  std::thread operator_at_console([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    rig.emu().console_home();
  });
  const double t0 = rig.now();
  const int32_t r = rig.activate(&why);
  const double took = rig.now() - t0;
  operator_at_console.join();
  ASSERT_EQ(r, 0) << why;
  // Not before the operator's Home and its homing time (busy) were over.
  EXPECT_GE(took, 0.45);
  const devio::OperatingStateMessage op = rig.emu().operating_state();
  EXPECT_EQ(op.state, OperatingState::kEnabled);
  EXPECT_TRUE(op.is_homed);
  EXPECT_FALSE(op.is_busy);
  EXPECT_EQ(rig.emu().counters().state_commands, 0u);
  EXPECT_TRUE(rig.emu().impedance() == devio::zero_impedance());
  ASSERT_TRUE(rig.loop(3.0, [](const vfix_device_state& s) {
    return s.operating_state == VFIX_OPSTATE_ENABLED && s.is_homed == 1;
  }));
}

// At once, not after the enable_timeout: clearing it is the operator's call.
TEST(DvrkMtm, ActivateRefusesAFaultWithTheReason) {
  Rig rig(RigArm({}, false));
  std::string why;
  ASSERT_EQ(rig.configure(&why), 0) << why;
  rig.emu().set_operating_state(OperatingState::kFault, true);
  const double t0 = rig.now();
  EXPECT_NE(rig.activate(&why), 0);
  EXPECT_LT(rig.now() - t0, 5.0);
  EXPECT_NE(why.find("FAULT"), std::string::npos) << why;
}

TEST(DvrkMtm, ActivateRefusesAnUnhomedArmAtOnceWhenHomingIsOff) {
  Rig rig(RigArm({}, false), [](simtest::Values& v) { v.set("home", 0.0); });
  std::string why;
  ASSERT_EQ(rig.configure(&why), 0) << why;
  const double t0 = rig.now();
  EXPECT_NE(rig.activate(&why), 0);
  EXPECT_LT(rig.now() - t0, 5.0) << "it waited for the enable_timeout (15 s)";
  EXPECT_NE(why.find("not homed (home it from the console"), std::string::npos) << why;
}

TEST(DvrkMtm, OneExactElementGoesOutAsServoCiAndTheArmRendersIt) {
  Rig rig;
  rig.start();
  const Vec3 p0 = rig.emu().position();
  const vfix_vf_element el = spring_at(p0 + Vec3(0, 0, 0.002), 200, 2);
  const CartesianImpedance expected = devio::impedance_from_element(el);
  ASSERT_TRUE(rig.until_impedance(expected, 3.0, [&](const vfix_device_state&) {
    return servo_ci({el}, Vec3::Zero());
  }));
  EXPECT_EQ(rig.stats().fallbacks, 0u);
  // The arm feels the spring: about k * 2 mm up, minus the hand's pull.
  rig.run(0.1, [&](const vfix_device_state&) { return servo_ci({el}, Vec3::Zero()); });
  EXPECT_GT(rig.emu().applied_force().z(), 0.05);
  EXPECT_LE(rig.emu().max_applied_force(), 5.0);
}

TEST(DvrkMtm, TwoElementsAndSaturationFallBackToTheBiasStream) {
  Rig rig;
  rig.start();
  const Vec3 p0 = rig.emu().position();
  const vfix_vf_element a = spring_at(p0, 100), b = spring_at(p0, 50);
  ASSERT_TRUE(rig.until_impedance(devio::constant_force(Vec3(1, 0, 0)), 3.0,
                                  [&](const vfix_device_state&) { return servo_ci({a, b}, Vec3(1, 0, 0)); }));
  EXPECT_GT(rig.stats().fallbacks, 0u);
  // 30 N asked, 5 N declared: 5 N along the same direction.
  ASSERT_TRUE(rig.until_impedance(devio::constant_force(Vec3(0, 0, -5)), 3.0,
                                  [&](const vfix_device_state&) { return servo_ci({a, b}, Vec3(0, 0, -30)); }));
  EXPECT_LE(rig.emu().max_applied_force(), 5.0 + 1e-9);
  // One element whose spring would pass the headroom: the stream too.
  const vfix_vf_element stiff = spring_at(p0 + Vec3(0, 0, 0.1), 1000);
  const uint64_t before = rig.stats().fallbacks;
  ASSERT_TRUE(rig.until_impedance(devio::constant_force(Vec3(0, 0, 5)), 3.0,
                                  [&](const vfix_device_state&) { return servo_ci({stiff}, Vec3(0, 0, 100)); }));
  EXPECT_GT(rig.stats().fallbacks, before);
  EXPECT_LE(rig.emu().max_applied_force(), 5.0 + 1e-9);
}

TEST(DvrkMtm, AnOlderHostsShortCommandStillStreamsForcesButNoElements) {
  Rig rig;
  rig.start();
  vfix_device_command cf = simtest::servo_cf(Vec3(0, 0, 2));
  cf.struct_size = offsetof(vfix_device_command, ci_count);  // before ABI 1.4's servo_ci fields
  ASSERT_TRUE(rig.until_impedance(devio::constant_force(Vec3(0, 0, 2)), 3.0,
                                  [&](const vfix_device_state&) { return cf; }));
  vfix_device_command ci = servo_ci({spring_at(Vec3::Zero(), 100)}, Vec3::Zero());
  ci.struct_size = offsetof(vfix_device_command, ci);
  EXPECT_EQ(rig.dev().write(rig.now(), ci), VFIX_RW_ERROR);
  EXPECT_TRUE(rig.until_impedance(devio::zero_impedance(), 3.0));
}

TEST(DvrkMtm, ServoCfStreamsTheSaturatedForce) {
  Rig rig;
  rig.start();
  ASSERT_TRUE(rig.until_impedance(devio::constant_force(Vec3(0, 3, 4)), 3.0, [&](const vfix_device_state&) {
    return simtest::servo_cf(Vec3(0, 6, 8));
  }));
  EXPECT_EQ(rig.stats().fallbacks, 0u);
}

CartesianImpedance holding(Rig& rig) {
  const vfix_vf_element el = spring_at(rig.emu().position(), 150);
  const CartesianImpedance ci = devio::impedance_from_element(el);
  EXPECT_TRUE(rig.until_impedance(ci, 3.0, [&](const vfix_device_state&) { return servo_ci({el}, Vec3::Zero()); }));
  return ci;
}

TEST(DvrkMtm, ZeroImpedanceOnDeactivate) {
  Rig rig;
  rig.start();
  holding(rig);
  ASSERT_EQ(rig.dev().api().deactivate(rig.dev().get()), 0);
  EXPECT_TRUE(rig.until_impedance(devio::zero_impedance(), 3.0));
}

TEST(DvrkMtm, ZeroImpedanceOnDestroy) {
  Rig rig;
  rig.start();
  holding(rig);
  rig.destroy();
  const double until = steady_s() + 3.0;
  while (!(rig.emu().impedance() == devio::zero_impedance()) && steady_s() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_TRUE(rig.emu().impedance() == devio::zero_impedance());
}

TEST(DvrkMtm, ZeroImpedanceOnCommandNone) {
  Rig rig;
  rig.start();
  holding(rig);
  EXPECT_TRUE(rig.until_impedance(devio::zero_impedance(), 3.0,
                                  [](const vfix_device_state&) { return simtest::blank_command(); }));
}

TEST(DvrkMtm, StreamerSilencePastTheWatchdogZeroesTheArmAndAgesTheSample) {
  Rig rig;
  rig.start();
  const vfix_vf_element el = spring_at(rig.emu().position(), 150);
  holding(rig);
  const auto cmd = [&](const vfix_device_state&) { return servo_ci({el}, Vec3::Zero()); };
  rig.emu().set_silent(true);
  const double t_silent = rig.now();
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state&) { return rig.stats().silent_trips >= 1; }, cmd));
  EXPECT_TRUE(rig.until_impedance(devio::zero_impedance(), 3.0, cmd));
  rig.run(0.1, cmd);
  // The engine sees an old sample: its own watchdog can fire too.
  EXPECT_LT(rig.last().t_sample, t_silent + 0.05);
  EXPECT_GT(rig.now() - rig.last().t_sample, 0.05);
  // Still zero while the engine keeps asking for the element.
  EXPECT_TRUE(rig.emu().impedance() == devio::zero_impedance());
  // The streamer speaks again: the element comes back.
  rig.emu().set_silent(false);
  EXPECT_TRUE(rig.until_impedance(devio::impedance_from_element(el), 3.0, cmd));
  EXPECT_EQ(rig.stats().silent_trips, 1u);
}

TEST(DvrkMtm, NoWritesPastTheWatchdogZeroTheArm) {
  Rig rig;
  rig.start();
  holding(rig);
  // The engine stalls: reads only, no write, for much longer than 30 ms.
  ASSERT_TRUE(rig.until_impedance(devio::zero_impedance(), 3.0));
  EXPECT_GE(rig.stats().silent_trips, 1u);
  // Writes resume: the element is sent again even though it did not change.
  holding(rig);
}

TEST(DvrkMtm, APedalStreamerOnTheSameHostDoesNotTakeTheCommands) {
  Rig rig;
  rig.start();
  // A second streamer (the console's clutch) sends from its own port, what
  // a stock one sends (golden button_pressed.dgram).
  devio::UdpLink pedals;
  std::string error;
  ASSERT_TRUE(pedals.open(devio::Endpoint{0x7f000001u, 0}, false, error)) << error;
  char buf[256];
  const std::size_t n = devio::write_button("Button", std::span<char>(buf, sizeof buf));
  const uint64_t before = rig.stats().received;
  ASSERT_TRUE(pedals.send_to(devio::Endpoint{0x7f000001u, rig.port()}, std::as_bytes(std::span<const char>(buf, n))));
  // Taken (not a foreign sender), but no pedal: a null event says none.
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state&) { return rig.stats().received > before; }));
  EXPECT_EQ(rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER], 0u);
  EXPECT_EQ(rig.last().buttons, 0u);
  // The element still reaches the arm's streamer, however often the
  // pedal streamer speaks; nothing goes to the pedal streamer.
  const vfix_vf_element el = spring_at(rig.emu().position(), 120);
  rig.run(0.2, [&](const vfix_device_state&) {
    pedals.send_to(devio::Endpoint{0x7f000001u, rig.port()}, std::as_bytes(std::span<const char>(buf, n)));
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    return servo_ci({el}, Vec3::Zero());
  });
  EXPECT_TRUE(rig.emu().impedance() == devio::impedance_from_element(el));
  std::size_t got = 0;
  std::byte in[1100];
  int to_pedals = 0;
  while (pedals.receive(in, got) == devio::UdpLink::Received::kDatagram) ++to_pedals;
  EXPECT_EQ(to_pedals, 0);
}

// The stock {"Button":null}, press and release alike: no bit changes,
// nothing is refused, and the log says once what pedals need.
TEST(DvrkMtm, TheStockButtonEventChangesNoBitAndSaysWhatPedalsNeed) {
  LogCapture log;
  Rig rig({}, nullptr, 0, &log);
  rig.start();
  const uint64_t before = rig.stats().received;
  rig.emu().press("clutch", true);
  rig.emu().press("clutch", false);
  rig.emu().press("coag", true);
  ASSERT_TRUE(rig.loop(3.0, [&](const vfix_device_state&) {
    return !log.find("stock button events carry no press or release").empty();
  }));
  rig.run(0.1);
  EXPECT_EQ(rig.last().buttons, 0u);
  EXPECT_GT(rig.stats().received, before);
  EXPECT_EQ(rig.stats().rejected[VFIX_REJECT_MALFORMED], 0u);
  EXPECT_EQ(rig.stats().rejected[VFIX_REJECT_FOREIGN_SENDER], 0u);
  EXPECT_EQ(log.find("pedals need pedal_link: \"ros\"").size(), 1u) << log.all();
}

// The stock streamer's re-sends, refused as repeats and told at the end
// for what they are, with the rate.
TEST(DvrkMtm, DeactivateTellsTheRepeatsForWhatTheyAre) {
  emulate::MtmEmulatorOptions o;
  o.resend_rate = 0.2;
  LogCapture log;
  Rig rig(o, nullptr, 0, &log);
  rig.start();
  ASSERT_TRUE(rig.loop(5.0, [&](const vfix_device_state&) { return rig.stats().rejected[VFIX_REJECT_SEQUENCE] >= 20; }));
  EXPECT_LE(rig.stats().rejected[VFIX_REJECT_SEQUENCE], rig.emu().counters().resent);
  ASSERT_EQ(rig.dev().api().deactivate(rig.dev().get()), 0);
  const auto lines = log.find("measured_cp refused as repeated or stale of");
  ASSERT_EQ(lines.size(), 1u) << log.all();
  EXPECT_NE(lines[0].find("normal: a few per thousand, the stock streamer re-sends"), std::string::npos) << lines[0];
}

}  // namespace
}  // namespace vfix::mtmtest
