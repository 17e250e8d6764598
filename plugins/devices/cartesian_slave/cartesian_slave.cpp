// cartesian_slave: the paper's Cartesian slave (an XYZ admittance-controlled
// stage with a force sensor, the slave of Fig. 3) on a Simulink Real-Time
// target, over UDP: one fixed-size float64 command packet per write() (the
// MLC inputs x_des, v_des, f_des, n_d, admittance gain, mode) and state
// packets at the model's rate (position, velocity, the measured force, a
// status word). Wire format: engine/devio/slave_packet.hpp and
// docs/devices.md.
//
// Safety, in this order of defence:
//  - anything refused (a non-finite or out-of-workspace command, a mode the
//    slave does not take) is sent as a hold, and write() says VFIX_RW_ERROR;
//  - no valid state for `watchdog` seconds: the plugin sends hold whatever
//    it is told (counted in silent_trips), and the state's old t_sample
//    trips the engine's watchdog;
//  - deactivate and destroy send `hold_repeats` hold packets (UDP may lose
//    one);
//  - no write() for `watchdog` seconds while active (the engine stalled or
//    died between ticks): a thread of the plugin's own sends a hold
//    (counted in silent_trips too);
//  - the slave itself holds when commands stop for its own watchdog.
// Incoming datagrams are taken only from the configured peer, of exactly
// the packet's length, with a good checksum, in sequence, finite and within
// the declared limits (|force| within sensor_range); every other one is
// dropped and counted by reason (link_stats). With slave_send_port 0 the
// peer's port is learnt from the first valid state and then pinned: no
// other sender is followed until the next configure (a second one heard
// while configuring is refused as ambiguous; later ones are foreign, and
// the first is logged with both endpoints).
//
// Sequence policy: a state is taken when its sequence is after the newest
// taken (wrap-aware, RFC 1982), so stale, repeated and reordered packets
// are dropped, and by no more than max_sequence_jump, so that one packet
// far ahead cannot lock the slave's stream out. After a silence longer than
// the watchdog, an older sequence is taken: the slave's model may have
// restarted from 0 (logged). kRebaseAfter refused states in a row whose
// sequences follow each other show the slave's count: the newest is taken
// and the count followed from there (the one taken before them was the
// outlier).
#include "devio/slave_packet.hpp"
#include "devio/udp_link.hpp"
#include "devio/write_watchdog.hpp"

#include <vfix/sdk.hpp>
#include <vfix/struct_size.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <thread>

namespace {

using vfix::Vec3;
namespace sdk = vfix::sdk;
namespace devio = vfix::devio;
namespace wire = vfix::devio::slave;

constexpr uint32_t kFixed = 0;

class CartesianSlave final : public sdk::Device {
 public:
  static constexpr const char* kName = "cartesian_slave";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "A Cartesian admittance slave on a Simulink Real-Time target, over UDP float64 packets.";
  static constexpr auto kParams = sdk::schema(
      sdk::text("host", "127.0.0.1", "IPv4 address of the slave's target (the peer)."),
      sdk::integer("port", 25000, 1, 65535, "UDP port the slave's model receives commands on."),
      sdk::integer("slave_send_port", -1, -1, 65535,
                   "Port the slave sends its state from: -1 the same as port, 0 any port of host."),
      sdk::text("local_host", "127.0.0.1",
                "Address to bind; a non-loopback one opens the link to that network."),
      sdk::integer("local_port", 0, 0, 65535,
                   "Port to bind (the slave's model sends its state there); 0 an ephemeral one."),
      // The dVRK's PC-FPGA watchdog, the design card's default.
      sdk::real("watchdog", "s", 0.030, 0.001, 1.0, "Silence after which the slave is held.",
                kFixed),
      sdk::real("max_force", "N", 20, 0.01, 200,
                "Declared force limit: an admittance f_des beyond it is refused.", kFixed),
      // A Nano17's calibrated range is 12 to 70 N depending on axis and
      // calibration: a reading beyond the sensor's range is not a reading.
      sdk::real("sensor_range", "N", 50, 0.1, 1000,
                "A state whose force exceeds this on any axis is refused.", kFixed),
      sdk::vec3("workspace_min", "m", -0.5, -0.5, -0.5, -10, 10,
                "Lower corner of the box x_des must lie in."),
      sdk::vec3("workspace_max", "m", 0.5, 0.5, 0.5, -10, 10,
                "Upper corner of the box x_des must lie in."),
      sdk::real("max_speed", "m/s", 0.1, 0.001, 10, "Bound on the feed-forward velocity v_des."),
      sdk::real("connect_timeout", "s", 1.0, 0, 10,
                "configure() waits this long for a first state packet; 0 does not wait.", kFixed),
      sdk::integer("hold_repeats", 3, 1, 20, "Hold packets sent on deactivate and destroy."),
      sdk::integer("max_datagrams_per_read", 64, 1, 1024,
                   "Bound on the datagrams one read() drains."),
      // 1 s of states at the 1 kHz default, 4 s at 250 Hz: a gap longer
      // than that (a backlog) is followed after kRebaseAfter states.
      sdk::integer("max_sequence_jump", 1000, 1, 2147483647.0,
                   "A state whose sequence is more than this after the newest taken is refused.",
                   kFixed));
  static constexpr uint32_t kHost = sdk::index_of(kParams, "host");
  static constexpr uint32_t kPort = sdk::index_of(kParams, "port");
  static constexpr uint32_t kSlaveSendPort = sdk::index_of(kParams, "slave_send_port");
  static constexpr uint32_t kLocalHost = sdk::index_of(kParams, "local_host");
  static constexpr uint32_t kLocalPort = sdk::index_of(kParams, "local_port");
  static constexpr uint32_t kWatchdog = sdk::index_of(kParams, "watchdog");
  static constexpr uint32_t kMaxForce = sdk::index_of(kParams, "max_force");
  static constexpr uint32_t kSensorRange = sdk::index_of(kParams, "sensor_range");
  static constexpr uint32_t kWorkspaceMin = sdk::index_of(kParams, "workspace_min");
  static constexpr uint32_t kWorkspaceMax = sdk::index_of(kParams, "workspace_max");
  static constexpr uint32_t kMaxSpeed = sdk::index_of(kParams, "max_speed");
  static constexpr uint32_t kConnectTimeout = sdk::index_of(kParams, "connect_timeout");
  static constexpr uint32_t kHoldRepeats = sdk::index_of(kParams, "hold_repeats");
  static constexpr uint32_t kMaxDatagrams = sdk::index_of(kParams, "max_datagrams_per_read");
  static constexpr uint32_t kMaxSequenceJump = sdk::index_of(kParams, "max_sequence_jump");
  // Refused states in a row, in sequence among themselves, after which the
  // newest is taken.
  static constexpr int kRebaseAfter = 3;
  // configure listens this long past the first state for a second sender
  // before it pins the learnt port (slave_send_port 0).
  static constexpr double kPinSettle = 0.1;  // s

  // Every value of the schema is accepted: a workspace box that is empty
  // (min above max on an axis; the bounds are runtime) refuses every
  // servo_cp and admittance command, which is safe.
  // The addresses are checked here, not first in configure: a script
  // `vfix check` passes (it creates the device, it does not configure it)
  // names addresses the link can open.
  explicit CartesianSlave(const sdk::Context& ctx) : Device(ctx) {
    uint32_t peer = 0, local = 0;
    addresses(peer, local);
  }

  ~CartesianSlave() override {
    write_watchdog_.stop();
    if (link_.is_open()) send_holds();
    guard_.close();
  }

  void configure() override {
    std::string error;
    uint32_t peer_address = 0, local_address = 0;
    addresses(peer_address, local_address);
    const devio::Endpoint local{local_address, port_param(kLocalPort)};
    command_to_ = devio::Endpoint{peer_address, port_param(kPort)};
    // The script named a network address to bind: only then listen beyond loopback.
    if (!link_.open(local, /*allow_network=*/!local.is_loopback(), error))
      throw sdk::Error("cartesian_slave: local_host/local_port: " + error);
    const int send_port = static_cast<int>(params().number(kSlaveSendPort));
    const uint16_t from_port = send_port < 0 ? command_to_.port : static_cast<uint16_t>(send_port);
    link_.set_peer(devio::Endpoint{peer_address, from_port});
    // A new session: the port is learnt afresh (slave_send_port 0), the
    // sequence too.
    learn_port_ = from_port == 0;
    have_sequence_ = false;
    have_state_ = false;
    run_ = 0;
    foreign_warned_ = false;
    rebase_logged_ = false;
    foreign_seen_ = link_.counters().count_of(devio::Reject::kForeignSender);
    open_guard();

    // Our first hold tells the slave (or its emulator) where we are; wait
    // for its answer so that a wrong address is reported here, not as a
    // silent slave later.
    const double timeout = params().number(kConnectTimeout);
    using clock = std::chrono::steady_clock;
    const auto deadline = clock::now() + std::chrono::duration<double>(timeout);
    auto next_hold = clock::now();
    do {
      if (clock::now() >= next_hold) {
        send_command(hold_packet(0.0));
        next_hold += std::chrono::milliseconds(10);
      }
      if (drain()) {
        pending_first_ = true;
        if (from_port == 0) settle_pin();
        return;
      }
      if (timeout > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    } while (timeout > 0 && clock::now() < deadline);
    if (timeout <= 0) return;
    const devio::LinkCounters& c = link_.counters();
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", timeout);
    std::string why = "cartesian_slave: no valid state packet from " +
                      devio::to_string(link_.peer()) + " within " + seconds +
                      " s (is the slave's model running and sending to " +
                      devio::to_string(link_.local()) + "?)";
    for (std::size_t i = 0; i < static_cast<std::size_t>(devio::Reject::kCount); ++i) {
      const uint64_t n = c.rejected[i].load(std::memory_order_relaxed);
      if (n > 0)
        why += "; " + std::to_string(n) + " datagram(s) refused: " +
               devio::reject_name(static_cast<devio::Reject>(i));
    }
    link_.close();
    throw sdk::Error(why);
  }

  // Undo configure (ABI 2), and what on_error ends with: holds, then the
  // socket closed, so the next configure binds it afresh.
  void cleanup() override {
    write_watchdog_.stop();
    if (link_.is_open()) send_holds();
    guard_.close();
    link_.close();
  }

  // [main-thread] May run while the haptic thread still reads: it only
  // sends (the sequence is atomic, the socket call thread-safe).
  void deactivate() override {
    write_watchdog_.stop();
    send_holds();
    guarding_.store(false, std::memory_order_release);
    guard_.disarm();
  }

  void activate() override {
    guarding_.store(true, std::memory_order_release);
    // Armed while a moving command is out: after a hold (the loop's
    // final one, on stop) the slave is safe and a silence is no fault.
    write_watchdog_.start(
        params().number(kWatchdog), [this] { on_write_silence(); },
        [this] { return moving_.load(std::memory_order_acquire); });
  }

  vfix_rw_status read(double t, vfix_device_state& out) override {
    if (!std::isfinite(t)) return VFIX_RW_ERROR;
    warn_foreign();
    if (!clock_started_) {
      clock_started_ = true;
      t_last_valid_ = t;
      t_last_keepalive_ = t;
      if (pending_first_) t_sample_ = t;
    }
    const double watchdog = params().number(kWatchdog);
    if (drain(t - t_last_valid_ > watchdog)) {
      t_sample_ = t;
      t_last_valid_ = t;
    }
    const bool quiet = !(t - t_last_valid_ <= watchdog);
    if (quiet && !silent_) {
      silent_trips_.fetch_add(1, std::memory_order_relaxed);
      send_command(hold_packet(t));
      sdk::log(host(), VFIX_LOG_WARN, "cartesian_slave: no valid state within the watchdog: holding");
    }
    silent_ = quiet;
    // Inactive, nothing commands the slave: a hold now and then keeps it
    // holding and tells it where to send its state.
    if (lifecycle() != sdk::Lifecycle::kActive && t - t_last_keepalive_ >= watchdog) {
      send_command(hold_packet(t));
      t_last_keepalive_ = t;
    }

    vfix_device_state s{};
    s.struct_size = sizeof(s);
    vfix::store_identity(s.R_WT);  // an XYZ stage does not rotate its tool
    if (have_state_) {
      s.valid = VFIX_MEASURED_CP | VFIX_MEASURED_CV | VFIX_MEASURED_CF;
      s.t_sample = t_sample_;
      for (int k = 0; k < 3; ++k) {
        s.p_WT[k] = state_.position[k];
        s.v_WT_W[k] = state_.velocity[k];
        s.f_T_W[k] = state_.force[k];
      }
      const uint32_t st = state_.status;
      s.operating_state = (st & wire::kStatusFault) != 0     ? VFIX_OPSTATE_FAULT
                          : (st & wire::kStatusEnabled) != 0 ? VFIX_OPSTATE_ENABLED
                                                             : VFIX_OPSTATE_DISABLED;
      s.is_homed = (st & wire::kStatusHomed) != 0 ? 1u : 0u;
    } else {
      s.t_sample = kNever;  // nothing yet: the engine's watchdog sees silence
    }
    if (!sdk::deliver_state(s, out)) return VFIX_RW_ERROR;
    return VFIX_RW_OK;
  }

  vfix_rw_status write(double t, const vfix_device_command& cmd) override {
    write_watchdog_.note_write();
    wire::CommandPacket c = hold_packet(t);
    const vfix_rw_status status = packet_of(cmd, c);
    if (silent_) c = hold_packet(t);  // nothing to close the loop on: hold
    if (!std::isfinite(c.t_send)) c.t_send = 0.0;
    send_command(c);
    return status;
  }

  vfix_device_info info() const override {
    vfix_device_info i{};
    i.struct_size = sizeof(i);
    i.role = VFIX_ROLE_SLAVE;
    i.command_modes = VFIX_CMD_SERVO_CP | VFIX_CMD_ADMITTANCE;
    i.max_force = params().number(kMaxForce);
    i.watchdog = params().number(kWatchdog);
    return i;
  }

  bool link_stats(vfix_device_link_stats& out) const override {
    link_.counters().store(out);
    out.silent_trips = silent_trips_.load(std::memory_order_relaxed);
    out.fallbacks = 0;
    out.last_force = last_force_.load(std::memory_order_relaxed);
    return true;
  }

 private:
  static constexpr double kNever = -1e9;  // s: the t_sample of no sample

  uint16_t port_param(uint32_t i) const { return static_cast<uint16_t>(params().number(i)); }
  // [main] host and local_host as addresses; throws sdk::Error naming the
  // parameter for one that is not an IPv4 address, or for a peer on the
  // network with a loopback local_host (whose socket could not reach it).
  void addresses(uint32_t& peer, uint32_t& local) const {
    std::string error;
    if (!devio::parse_address(params().string(kHost), peer, error))
      throw sdk::Error("cartesian_slave: parameter 'host': " + error);
    if (!devio::parse_address(params().string(kLocalHost), local, error))
      throw sdk::Error("cartesian_slave: parameter 'local_host': " + error);
    if (!devio::Endpoint{peer, 0}.is_loopback() && devio::Endpoint{local, 0}.is_loopback())
      throw sdk::Error("cartesian_slave: host " + params().string(kHost) +
                       " is not on loopback but local_host is: set local_host to this "
                       "machine's address on the slave's network (or 0.0.0.0)");
  }

  static wire::CommandPacket hold_packet(double t) noexcept {
    wire::CommandPacket c;
    c.mode = wire::Mode::kHold;
    c.t_send = t;
    return c;
  }

  // The command as a packet; VFIX_RW_ERROR (and `c` left the hold) for
  // what the slave must not be sent.
  vfix_rw_status packet_of(const vfix_device_command& cmd, wire::CommandPacket& c) const noexcept {
    if (!sdk::command_covers(cmd, offsetof(vfix_device_command, admittance_gain) +
                                            sizeof(vfix_device_command::admittance_gain)))
      return VFIX_RW_ERROR;
    if (cmd.mode == VFIX_CMD_NONE) return VFIX_RW_OK;
    if (cmd.mode != VFIX_CMD_SERVO_CP && cmd.mode != VFIX_CMD_ADMITTANCE) return VFIX_RW_ERROR;
    const Vec3 x = vfix::as_vec3(cmd.p_des_WT);
    const Vec3 v = vfix::as_vec3(cmd.v_des_WT_W);
    const Vec3 lo = params().vector(kWorkspaceMin), hi = params().vector(kWorkspaceMax);
    if (!x.allFinite() || !(x.array() >= lo.array()).all() || !(x.array() <= hi.array()).all())
      return VFIX_RW_ERROR;
    if (!v.allFinite() || !(v.norm() <= params().number(kMaxSpeed))) return VFIX_RW_ERROR;
    Vec3 n = Vec3::Zero();
    if (cmd.mode == VFIX_CMD_ADMITTANCE) {
      const Vec3 n_raw = vfix::as_vec3(cmd.n_d_W);
      if (!n_raw.allFinite() || !std::isfinite(cmd.f_des) ||
          !(std::fabs(cmd.f_des) <= params().number(kMaxForce)) ||
          !(cmd.admittance_gain >= 0.0 && cmd.admittance_gain <= wire::kMaxAdmittanceGain))
        return VFIX_RW_ERROR;
      // The wire wants a unit n_d or zero; a tiny one is no direction.
      const double norm = n_raw.norm();
      if (!std::isfinite(norm)) return VFIX_RW_ERROR;
      if (norm > 1e-9) n = n_raw / norm;
      c.mode = wire::Mode::kAdmittance;
      c.f_des = cmd.f_des;
      c.admittance_gain = cmd.admittance_gain;
    } else {
      c.mode = wire::Mode::kServoCp;
    }
    for (int k = 0; k < 3; ++k) {
      c.x_des[k] = x[k];
      c.v_des[k] = v[k];
      c.n_d[k] = n[k];
    }
    return VFIX_RW_OK;
  }

  // [haptic-thread, or main while configuring] Encode and send; the
  // sequence counts every packet sent (atomic: deactivate() on the main
  // thread may send while read() does).
  void send_command(wire::CommandPacket c) noexcept {
    c.sequence = tx_sequence_.fetch_add(1, std::memory_order_relaxed);
    wire::PacketBytes bytes;
    wire::encode(c, bytes);
    if (link_.send_to(command_to_, bytes)) {
      last_force_.store(c.mode == wire::Mode::kAdmittance ? std::fabs(c.f_des) : 0.0,
                        std::memory_order_relaxed);
      moving_.store(c.mode != wire::Mode::kHold, std::memory_order_release);
    }
    // What the guardian sends if vfix dies now: a hold the slave takes,
    // i.e. one sequence number after this packet's.
    if (guard_.is_open() && guarding_.load(std::memory_order_acquire)) {
      wire::CommandPacket hold = hold_packet(c.t_send);
      hold.sequence = c.sequence + 1;
      wire::PacketBytes h;
      wire::encode(hold, h);
      guard_.arm(command_to_.address, command_to_.port, h.data(), h.size());
    }
  }

  // [main, configure] A slot with the guardian, which sends a hold on a
  // copy of this socket if vfix dies or stalls: the slave's model should
  // hold on its own watchdog, but one built without it would press on with
  // the last f_des. A host that offers a guardian and gives no slot fails
  // the configure.
  void open_guard() {
    if (guard_.is_open() || !sdk::GuardSlot::offered(host())) return;
    std::string why;
    const double timeout = sdk::GuardSlot::timeout_for(params().number(kWatchdog));
    if (!guard_.open(host(), link_.fd(), "cartesian_slave", timeout, why)) {
      link_.close();
      throw sdk::Error("cartesian_slave: the guardian gives no slot: " + why);
    }
  }

  // The no-write watchdog (devio::WriteWatchdog, a thread of its own
  // while active): the slave's model should hold when commands stop, but a
  // model built without that watchdog would press on with the last f_des;
  // this one does not rely on it. send_command is a sendto and atomics.
  void on_write_silence() {
    send_command(hold_packet(0.0));
    silent_trips_.fetch_add(1, std::memory_order_relaxed);
    sdk::log(host(), VFIX_LOG_WARN, "cartesian_slave: no command from the engine past the watchdog: holding");
  }

  void send_holds() noexcept {
    const int n = static_cast<int>(params().number(kHoldRepeats));
    for (int i = 0; i < n; ++i) send_command(hold_packet(0.0));
  }

  // [haptic-thread] Every pending datagram, at most max_datagrams_per_read;
  // the newest valid state kept. True when one was. `restart_ok`: after a
  // silence, the first valid state is taken whatever its sequence.
  bool drain(bool restart_ok = false) noexcept {
    const int limit = static_cast<int>(params().number(kMaxDatagrams));
    const double range = params().number(kSensorRange);
    const uint32_t max_jump = static_cast<uint32_t>(params().number(kMaxSequenceJump));
    bool got = false;
    std::array<std::byte, wire::kPacketBytes + 1> buf;
    for (int i = 0; i < limit; ++i) {
      std::size_t n = 0;
      const devio::UdpLink::Received r = link_.receive(buf, n, /*keep_spare=*/1);
      if (r == devio::UdpLink::Received::kNothing) break;
      if (r == devio::UdpLink::Received::kRejected) continue;
      wire::StatePacket s;
      const wire::DecodeResult d = wire::decode(std::span<const std::byte>(buf.data(), n), s);
      if (!d) {
        link_.counters().count(d.reason);
        continue;
      }
      if (!(std::fabs(s.force[0]) <= range && std::fabs(s.force[1]) <= range &&
            std::fabs(s.force[2]) <= range)) {
        link_.counters().count(devio::Reject::kValue);
        continue;
      }
      if (have_sequence_) {
        const bool after = wire::sequence_after(s.sequence, newest_sequence_);
        const bool jump = after && s.sequence - newest_sequence_ > max_jump;
        if (jump || (!after && !restart_ok)) {
          // Refused, unless the refused ones follow each other and so show
          // the slave's count, the one taken before them the outlier.
          if (run_ > 0 && wire::sequence_after(s.sequence, run_last_) && s.sequence - run_last_ <= max_jump)
            ++run_;
          else
            run_ = 1;
          run_last_ = s.sequence;
          if (run_ < kRebaseAfter) {
            // Far ahead is an implausible value (as the dVRK's far-future
            // Timestamp is); behind, a stale sequence.
            link_.counters().count(jump ? devio::Reject::kValue : devio::Reject::kSequence);
            continue;
          }
          if (!rebase_logged_) {
            rebase_logged_ = true;
            sdk::log(host(), VFIX_LOG_WARN,
                     "cartesian_slave: state sequences in a row disagreed with the one taken before "
                     "them: it was an outlier (refused ones counted); following the slave's count again");
          }
        } else if (!after) {
          sdk::log(host(), VFIX_LOG_WARN,
                   "cartesian_slave: state sequence restarted after a silence (slave restarted?)");
        }
      }
      restart_ok = false;
      run_ = 0;
      state_ = s;
      newest_sequence_ = s.sequence;
      have_sequence_ = true;
      have_state_ = true;
      got = true;
      if (learn_port_) {
        // The first valid state names the slave's port: from now on only
        // that one is heard.
        learn_port_ = false;
        link_.pin_port(link_.last_sender().port);
      }
    }
    return got;
  }

  // [main, configure] The port was learnt from the first state: listen a
  // little longer, and refuse to guess between two senders.
  void settle_pin() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(kPinSettle);
    const devio::Endpoint pinned = link_.peer();
    while (std::chrono::steady_clock::now() < until) {
      drain();
      const uint64_t foreign = link_.counters().count_of(devio::Reject::kForeignSender);
      if (foreign != foreign_seen_ && link_.last_foreign().address == pinned.address) {
        const std::string other = devio::to_string(link_.last_foreign());
        link_.close();
        throw sdk::Error("cartesian_slave: two senders of state on " + devio::to_string(pinned) +
                         "'s host: " + devio::to_string(pinned) + " and " + other +
                         "; stop the one that is not the slave, or set slave_send_port to the "
                         "slave's port");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  // [haptic] The first foreign sender of the session, in the log once
  // (written without allocating).
  void warn_foreign() noexcept {
    if (foreign_warned_) return;
    if (link_.counters().count_of(devio::Reject::kForeignSender) == foreign_seen_) return;
    foreign_warned_ = true;
    char line[200];
    std::size_t n = 0;
    auto put = [&](const char* text) {
      while (*text != '\0' && n + 1 < sizeof line) line[n++] = *text++;
      line[n] = '\0';
    };
    char a[24], b[24];
    devio::format_endpoint(link_.last_foreign(), a, sizeof a);
    devio::format_endpoint(link_.peer(), b, sizeof b);
    put("cartesian_slave: datagrams from ");
    put(a);
    put(", not the slave at ");
    put(b);
    put(" (the link is pinned to it): refused, counted as foreign sender");
    sdk::log(host(), VFIX_LOG_WARN, line);
  }

  devio::UdpLink link_;
  devio::Endpoint command_to_{};
  std::atomic<uint32_t> tx_sequence_{0};
  std::atomic<uint64_t> silent_trips_{0};
  // N: |f_des| of the last command sent (0 for hold and servo_cp), what
  // link_stats reports as last_force.
  std::atomic<double> last_force_{0.0};
  devio::WriteWatchdog write_watchdog_;
  // The last command sent moves the slave (not a hold): what the no-write
  // watchdog guards.
  std::atomic<bool> moving_{false};
  // Active: each send keeps the guardian's hold one sequence ahead.
  std::atomic<bool> guarding_{false};
  sdk::GuardSlot guard_;

  // Haptic-thread state (configure() writes it before the loop runs).
  wire::StatePacket state_{};
  bool have_state_ = false;
  bool pending_first_ = false;  // configure() received a state before any read
  bool have_sequence_ = false;
  uint32_t newest_sequence_ = 0;
  int run_ = 0;              // refused states in a row, in sequence among themselves
  uint32_t run_last_ = 0;
  bool rebase_logged_ = false;
  bool learn_port_ = false;  // slave_send_port 0, before the first valid state
  bool foreign_warned_ = false;
  uint64_t foreign_seen_ = 0;  // the foreign count when the session began
  bool clock_started_ = false;
  bool silent_ = false;
  double t_sample_ = kNever;
  double t_last_valid_ = 0.0;
  double t_last_keepalive_ = 0.0;
};

}  // namespace

VFIX_DEVICE_PLUGIN(CartesianSlave)
