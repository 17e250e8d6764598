// The cartesian_slave plugin (the built .so, through the C ABI) against a
// raw socket playing the slave, on engine time the test chooses: what it
// accepts, what it refuses and counts, what it sends when told something it
// must not pass on, and the holds of silence, deactivate and destroy.
#include "slave_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace vfix::slavetest {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
const Vec3 kHome(0.01, 0.02, 0.03);

class PluginLink : public ::testing::Test {
 protected:
  void SetUp() override {
    dev_ = std::make_unique<simtest::Device>(lib_, slave_values(lib_, fake_.port(), 0.0));
    dev_->start();  // configure sends a hold: the fake learns where the plugin is
    wire::CommandPacket c;
    ASSERT_TRUE(fake_.receive_command(c));
    EXPECT_EQ(c.mode, wire::Mode::kHold);
  }

  // Send a datagram and read at t until the plugin's link has handled it.
  vfix_device_state deliver(std::span<const std::byte> datagram, double t,
                            devio::UdpLink* from = nullptr) {
    const uint64_t before = handled(link_stats(*dev_));
    if (from != nullptr) {
      EXPECT_TRUE(from->send_to(fake_.link.last_sender(), datagram));
    } else {
      EXPECT_TRUE(fake_.send(datagram));
    }
    vfix_device_state s = simtest::blank_state();
    EXPECT_TRUE(read_until_handled(*dev_, t, before, s));
    return s;
  }
  vfix_device_state deliver(const wire::StatePacket& p, double t) { return deliver(bytes_of(p), t); }

  // The command the fake receives after write(t, cmd), and write's status.
  wire::CommandPacket sent_for(const vfix_device_command& cmd, double t, int32_t* status) {
    *status = dev_->write(t, cmd);
    wire::CommandPacket c;
    EXPECT_TRUE(fake_.receive_command(c));
    return c;
  }

  simtest::Library lib_{cartesian_slave_path()};
  FakeSlave fake_;
  std::unique_ptr<simtest::Device> dev_;
};

TEST_F(PluginLink, DeclaresASlave) {
  const vfix_device_info i = dev_->info();
  EXPECT_EQ(i.role, static_cast<uint32_t>(VFIX_ROLE_SLAVE));
  EXPECT_EQ(i.command_modes, VFIX_CMD_SERVO_CP | VFIX_CMD_ADMITTANCE);
  EXPECT_EQ(i.max_force, 20.0);
  EXPECT_EQ(i.watchdog, 0.030);
}

TEST_F(PluginLink, TakesAValidStateAndStampsItWithTheReadsTime) {
  vfix_device_state s = simtest::blank_state();
  ASSERT_EQ(dev_->read(0.0, s), VFIX_RW_OK);
  EXPECT_EQ(s.valid, 0u);  // nothing yet: an old stamp, the engine's watchdog sees silence
  EXPECT_GT(0.0 - s.t_sample, 1.0);

  s = deliver(state(10, kHome, Vec3(0, 0, 0.5)), 0.004);
  EXPECT_EQ(s.valid, VFIX_MEASURED_CP | VFIX_MEASURED_CV | VFIX_MEASURED_CF);
  EXPECT_EQ(s.t_sample, 0.004);
  EXPECT_EQ(as_vec3(s.p_WT), kHome);
  EXPECT_EQ(as_vec3(s.f_T_W), Vec3(0, 0, 0.5));
  EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_ENABLED));
  EXPECT_EQ(s.is_homed, 1u);
  EXPECT_EQ(s.R_WT[0], 1.0);
  EXPECT_EQ(link_stats(*dev_).received, 1u);

  // A state that says FAULT is reported, and (ABI 2) faults the device:
  // read says VFIX_RW_FAULT, and goes on saying it until on_error.
  const uint64_t before = handled(link_stats(*dev_));
  EXPECT_TRUE(fake_.send(bytes_of(state(11, kHome, Vec3::Zero(),
                                         wire::kStatusEnabled | wire::kStatusFault))));
  s = simtest::blank_state();
  EXPECT_TRUE(read_until_handled(*dev_, 0.005, before, s, VFIX_RW_FAULT));
  EXPECT_EQ(s.operating_state, static_cast<uint32_t>(VFIX_OPSTATE_FAULT));
  EXPECT_EQ(dev_->read(0.006, s), VFIX_RW_FAULT);
}

TEST_F(PluginLink, RefusesAndCountsEveryBadDatagram) {
  vfix_device_state s = deliver(state(10, kHome), 0.0);
  ASSERT_EQ(s.t_sample, 0.0);

  struct Case {
    const char* what;
    std::vector<std::byte> datagram;
    int reason;
  };
  auto raw = [](const wire::PacketBytes& b) { return std::vector<std::byte>(b.begin(), b.end()); };
  auto edited = [&](const wire::StatePacket& p, std::size_t f, double v) {
    wire::PacketBytes b = bytes_of(p);
    wire::set_field(b, f, v);
    wire::seal(b);
    return raw(b);
  };
  const wire::StatePacket next = state(11, Vec3(0.1, 0.1, 0.1));
  std::vector<Case> cases;
  {
    std::vector<std::byte> b = raw(bytes_of(next));
    b.pop_back();
    cases.push_back({"one byte short", b, VFIX_REJECT_LENGTH});
  }
  cases.push_back({"empty", {}, VFIX_REJECT_LENGTH});
  cases.push_back({"oversize", std::vector<std::byte>(600, std::byte{0x41}), VFIX_REJECT_OVERSIZE});
  {
    std::vector<std::byte> b = raw(bytes_of(next));
    b[60] ^= std::byte{1};
    cases.push_back({"flipped bit", b, VFIX_REJECT_CHECKSUM});
  }
  cases.push_back({"wrong magic", edited(next, wire::idx::kMagic, 42.0), VFIX_REJECT_MALFORMED});
  cases.push_back({"a command packet", raw(bytes_of(wire::CommandPacket{})), VFIX_REJECT_MALFORMED});
  cases.push_back({"repeated sequence", raw(bytes_of(state(10, Vec3(0.1, 0.1, 0.1)))),
                   VFIX_REJECT_SEQUENCE});
  cases.push_back({"stale sequence", raw(bytes_of(state(9, Vec3(0.1, 0.1, 0.1)))),
                   VFIX_REJECT_SEQUENCE});
  cases.push_back({"stale across the wrap", raw(bytes_of(state(0x80000010u, Vec3(0.1, 0.1, 0.1)))),
                   VFIX_REJECT_SEQUENCE});
  cases.push_back({"NaN position", edited(next, wire::idx::kPosition + 1, kNan), VFIX_REJECT_VALUE});
  cases.push_back({"infinite velocity",
                   edited(next, wire::idx::kVelocity, std::numeric_limits<double>::infinity()),
                   VFIX_REJECT_VALUE});
  cases.push_back({"force beyond the protocol", edited(next, wire::idx::kForce, 5000.0),
                   VFIX_REJECT_VALUE});
  // Within the protocol's 1000 N but beyond this sensor's 50 N range.
  cases.push_back({"force beyond the sensor", raw(bytes_of(state(11, kHome, Vec3(0, 0, 80)))),
                   VFIX_REJECT_VALUE});
  cases.push_back({"unknown status bit", edited(next, wire::idx::kStatus, 1024.0),
                   VFIX_REJECT_VALUE});

  double t = 0.0;
  for (const Case& c : cases) {
    t += 0.001;  // all within the watchdog: no restart is allowed for
    const vfix_device_link_stats before = link_stats(*dev_);
    s = deliver(std::span<const std::byte>(c.datagram.data(), c.datagram.size()), t);
    const vfix_device_link_stats after = link_stats(*dev_);
    EXPECT_EQ(after.rejected[c.reason], before.rejected[c.reason] + 1) << c.what;
    EXPECT_EQ(as_vec3(s.p_WT), kHome) << c.what;  // the last good state stands
    EXPECT_EQ(s.t_sample, 0.0) << c.what;         // and so does its age
  }
  // A good packet from anyone but the peer.
  devio::UdpLink stranger;
  std::string error;
  ASSERT_TRUE(stranger.open(devio::Endpoint{}, false, error)) << error;
  const wire::PacketBytes good = bytes_of(next);
  s = deliver(good, t += 0.001, &stranger);
  EXPECT_EQ(link_stats(*dev_).rejected[VFIX_REJECT_FOREIGN_SENDER], 1u);
  EXPECT_EQ(as_vec3(s.p_WT), kHome);

  // The same good packet from the peer is taken.
  s = deliver(good, t += 0.001);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0.1, 0.1, 0.1));
  EXPECT_EQ(s.t_sample, t);
  const vfix_device_link_stats end = link_stats(*dev_);
  EXPECT_EQ(end.silent_trips, 0u);
  uint64_t refused = 0;
  for (uint64_t r : end.rejected) refused += r;
  EXPECT_EQ(refused, cases.size() + 1);
}

TEST_F(PluginLink, SequencesWrapAndASilenceAllowsARestart) {
  vfix_device_state s = deliver(state(0xFFFFFFFEu, kHome), 0.000);
  s = deliver(state(0xFFFFFFFFu, Vec3(0, 0, 1e-3)), 0.001);
  s = deliver(state(0u, Vec3(0, 0, 2e-3)), 0.002);  // the wrap
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 2e-3));
  s = deliver(state(1u, Vec3(0, 0, 3e-3)), 0.003);
  EXPECT_EQ(link_stats(*dev_).rejected[VFIX_REJECT_SEQUENCE], 0u);

  // A restarted slave counts from 0 again: refused while the link is live...
  s = deliver(state(0u, Vec3(0, 0, 4e-3)), 0.004);
  EXPECT_EQ(link_stats(*dev_).rejected[VFIX_REJECT_SEQUENCE], 1u);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 3e-3));
  // ...and taken after a silence longer than the watchdog.
  ASSERT_EQ(dev_->read(0.100, s), VFIX_RW_OK);
  EXPECT_EQ(link_stats(*dev_).silent_trips, 1u);
  s = deliver(state(0u, Vec3(0, 0, 5e-3)), 0.101);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 5e-3));
  EXPECT_EQ(s.t_sample, 0.101);
  s = deliver(state(1u, Vec3(0, 0, 6e-3)), 0.102);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 6e-3));
}

// A sequence more than max_sequence_jump (1000) ahead is refused as an
// implausible value; the stream goes on from where it was.
TEST_F(PluginLink, ASequenceFarAheadIsRefused) {
  vfix_device_state s = deliver(state(10, kHome), 0.000);
  s = deliver(state(10 + 1001, Vec3(0, 0, 0.2)), 0.001);
  EXPECT_EQ(link_stats(*dev_).rejected[VFIX_REJECT_VALUE], 1u);
  EXPECT_EQ(as_vec3(s.p_WT), kHome);
  s = deliver(state(11, Vec3(0, 0, 1e-3)), 0.002);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 1e-3));
  s = deliver(state(11 + 1000, Vec3(0, 0, 2e-3)), 0.003);  // at the bound: taken
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 2e-3));
}

// An outlier that got in (here the session's first state, with nothing to
// judge it by) holds the real stream back for two states: the third in
// sequence among themselves is taken, and the count followed from there.
TEST_F(PluginLink, AnOutlierThatGotInHoldsTheStreamBackForTwoStates) {
  vfix_device_state s = deliver(state(0x7fff0000u, Vec3(0, 0, 0.2)), 0.000);
  ASSERT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 0.2));
  s = deliver(state(10, Vec3(0, 0, 1e-3)), 0.001);
  s = deliver(state(11, Vec3(0, 0, 2e-3)), 0.002);
  EXPECT_EQ(link_stats(*dev_).rejected[VFIX_REJECT_SEQUENCE], 2u);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 0.2));
  s = deliver(state(12, Vec3(0, 0, 3e-3)), 0.003);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 3e-3));
  s = deliver(state(13, Vec3(0, 0, 4e-3)), 0.004);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 4e-3));
  EXPECT_EQ(link_stats(*dev_).rejected[VFIX_REJECT_SEQUENCE], 2u);
  // Stale ones that repeat each other never rebase.
  for (int i = 0; i < 5; ++i) deliver(state(5, Vec3(0, 0, 0.3)), 0.005);
  s = deliver(state(14, Vec3(0, 0, 5e-3)), 0.006);
  EXPECT_EQ(as_vec3(s.p_WT), Vec3(0, 0, 5e-3));
  EXPECT_EQ(link_stats(*dev_).rejected[VFIX_REJECT_SEQUENCE], 7u);
}

TEST_F(PluginLink, SilenceSendsHoldWhateverTheCommand) {
  vfix_device_state s = deliver(state(1, kHome), 0.0);
  const vfix_device_command press = simtest::admittance(kHome, Vec3(0, 0, -1), 0.7);
  int32_t status = -1;
  wire::CommandPacket c = sent_for(press, 0.0, &status);
  EXPECT_EQ(status, VFIX_RW_OK);
  EXPECT_EQ(c.mode, wire::Mode::kAdmittance);

  // 50 ms of nothing: past the 30 ms watchdog.
  ASSERT_EQ(dev_->read(0.050, s), VFIX_RW_OK);
  EXPECT_EQ(link_stats(*dev_).silent_trips, 1u);
  ASSERT_TRUE(fake_.receive_command(c));  // the plugin's own hold, on the trip
  EXPECT_EQ(c.mode, wire::Mode::kHold);
  EXPECT_EQ(s.t_sample, 0.0);  // old: the engine's watchdog trips too
  c = sent_for(press, 0.050, &status);
  EXPECT_EQ(c.mode, wire::Mode::kHold);
  ASSERT_EQ(dev_->read(0.060, s), VFIX_RW_OK);
  EXPECT_EQ(link_stats(*dev_).silent_trips, 1u);  // one trip per silence

  // The slave speaks again: commands pass again.
  s = deliver(state(2, kHome), 0.070);
  EXPECT_EQ(s.t_sample, 0.070);
  c = sent_for(press, 0.070, &status);
  EXPECT_EQ(c.mode, wire::Mode::kAdmittance);
  ASSERT_EQ(dev_->read(0.200, s), VFIX_RW_OK);
  EXPECT_EQ(link_stats(*dev_).silent_trips, 2u);
}

TEST_F(PluginLink, RefusedCommandsAreSentAsHold) {
  deliver(state(1, kHome), 0.0);
  auto with = [](vfix_device_command c, auto edit) {
    edit(c);
    return c;
  };
  const vfix_device_command press = simtest::admittance(kHome, Vec3(0, 0, -1), 0.7);
  struct Case {
    const char* what;
    vfix_device_command cmd;
  };
  const Case refused[] = {
      {"NaN x_des", simtest::servo_cp(Vec3(kNan, 0, 0))},
      {"x_des outside the workspace", simtest::servo_cp(Vec3(0.6, 0, 0))},
      {"v_des too fast", simtest::servo_cp(kHome, Vec3(0, 0, 1.0))},
      {"NaN v_des", simtest::servo_cp(kHome, Vec3(0, kNan, 0))},
      {"f_des over max_force", simtest::admittance(kHome, Vec3(0, 0, -1), 25.0)},
      {"NaN f_des", simtest::admittance(kHome, Vec3(0, 0, -1), kNan)},
      {"NaN n_d", simtest::admittance(kHome, Vec3(kNan, 0, -1), 0.7)},
      {"negative gain", simtest::admittance(kHome, Vec3(0, 0, -1), 0.7, -0.1)},
      {"gain too large", simtest::admittance(kHome, Vec3(0, 0, -1), 0.7, 3.0)},
      {"servo_cf", simtest::servo_cf(Vec3(0, 0, 1))},
      {"unknown mode", with(press, [](vfix_device_command& c) { c.mode = 77; })},
      {"struct too small", with(press, [](vfix_device_command& c) { c.struct_size = 16; })},
  };
  double t = 0.0;
  uint32_t last_sequence = 0;
  for (const Case& k : refused) {
    int32_t status = -1;
    const wire::CommandPacket c = sent_for(k.cmd, t += 0.001, &status);
    EXPECT_EQ(status, VFIX_RW_ERROR) << k.what;
    EXPECT_EQ(c.mode, wire::Mode::kHold) << k.what;
    EXPECT_TRUE(wire::sequence_after(c.sequence, last_sequence)) << k.what;
    last_sequence = c.sequence;
  }
  int32_t status = -1;
  wire::CommandPacket c = sent_for(simtest::blank_command(), t += 0.001, &status);
  EXPECT_EQ(status, VFIX_RW_OK);
  EXPECT_EQ(c.mode, wire::Mode::kHold);

  c = sent_for(simtest::admittance(Vec3(0.001, 0.002, 0.003), Vec3(0, 0, -2), 0.7, 0.01),
               t += 0.001, &status);
  EXPECT_EQ(status, VFIX_RW_OK);
  EXPECT_EQ(c.mode, wire::Mode::kAdmittance);
  EXPECT_EQ(c.x_des[1], 0.002);
  EXPECT_EQ(c.n_d[2], -1.0);  // normalised: the wire wants a unit n_d
  EXPECT_EQ(c.f_des, 0.7);
  EXPECT_EQ(c.admittance_gain, 0.01);
  EXPECT_EQ(c.t_send, t);

  c = sent_for(simtest::servo_cp(Vec3(-0.001, 0, 0.02), Vec3(0.01, 0, 0)), t += 0.001, &status);
  EXPECT_EQ(status, VFIX_RW_OK);
  EXPECT_EQ(c.mode, wire::Mode::kServoCp);
  EXPECT_EQ(c.x_des[0], -0.001);
  EXPECT_EQ(c.v_des[0], 0.01);
}

TEST_F(PluginLink, DeactivateAndDestroySendHolds) {
  deliver(state(1, kHome), 0.0);
  int32_t status = -1;
  sent_for(simtest::admittance(kHome, Vec3(0, 0, -1), 0.7), 0.001, &status);
  ASSERT_EQ(dev_->api().deactivate(dev_->get()), 0);
  wire::CommandPacket last;
  EXPECT_EQ(fake_.drain_commands(&last), 3);  // hold_repeats
  EXPECT_EQ(last.mode, wire::Mode::kHold);
  // Inactive: commands are refused, holds keep the slave still.
  EXPECT_EQ(dev_->write(0.002, simtest::admittance(kHome, Vec3(0, 0, -1), 0.7)), VFIX_RW_ERROR);

  char error[256] = {0};
  ASSERT_EQ(dev_->api().activate(dev_->get(), error, sizeof error), 0) << error;
  sent_for(simtest::admittance(kHome, Vec3(0, 0, -1), 0.7), 0.003, &status);
  dev_.reset();  // destroyed while active
  EXPECT_EQ(fake_.drain_commands(&last), 3);
  EXPECT_EQ(last.mode, wire::Mode::kHold);
}

TEST(PluginConfigure, ReportsASilentSlaveByAddress) {
  simtest::Library lib(cartesian_slave_path());
  FakeSlave mute;  // bound, never answers
  simtest::Device dev(lib, slave_values(lib, mute.port(), 0.2));
  char error[512] = {0};
  ASSERT_NE(dev.api().configure(dev.get(), error, sizeof error), 0);
  const std::string why = error;
  EXPECT_NE(why.find("no valid state packet from 127.0.0.1:" + std::to_string(mute.port())),
            std::string::npos)
      << why;
  wire::CommandPacket c;
  EXPECT_TRUE(mute.receive_command(c));  // it did announce itself with a hold
  EXPECT_EQ(c.mode, wire::Mode::kHold);
}

// Refused when created, not first when configured: `vfix check` creates
// the devices (it opens none), so a script it passes names addresses the
// link can open.
TEST(PluginCreate, NamesTheBadAddressParameter) {
  simtest::Library lib(cartesian_slave_path());
  auto refusal = [&](const simtest::Values& v) {
    char error[512] = {0};
    void* inst = lib.factory().create_plugin(&lib.factory(), 0, nullptr, v.data(), error,
                                             sizeof error);
    EXPECT_EQ(inst, nullptr) << "created";
    if (inst != nullptr) lib.factory().destroy_plugin(&lib.factory(), 0, inst);
    return std::string(error);
  };
  {
    simtest::Values v = slave_values(lib, 25000, 0.0);
    v.set("host", std::string("slave.lab"));
    const std::string why = refusal(v);
    EXPECT_NE(why.find("parameter 'host'"), std::string::npos) << why;
  }
  {
    simtest::Values v = slave_values(lib, 25000, 0.0);
    v.set("local_host", std::string("this-pc"));
    const std::string why = refusal(v);
    EXPECT_NE(why.find("parameter 'local_host'"), std::string::npos) << why;
  }
  {
    // A slave on the lab network needs a local address on it: loopback
    // cannot reach it, and the plugin never listens beyond loopback unless
    // the script names the address.
    simtest::Values v = slave_values(lib, 25000, 0.0);
    v.set("host", std::string("192.168.1.20"));
    const std::string why = refusal(v);
    EXPECT_NE(why.find("local_host"), std::string::npos) << why;
  }
}

}  // namespace
}  // namespace vfix::slavetest
