#include "emulate/slave_emulator.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace vfix::emulate {

// Named for unity builds, which merge this file with the MTM emulator's.
namespace slave_wire = devio::slave;

sim::SlaveModelParams default_slave_model_params() noexcept {
  // sim_slave's schema defaults: a 2 kg ball-screw stage, its PD at about
  // 20 Hz, silicone-like contact, a Nano17-like sensor.
  sim::SlaveModelParams p;
  p.stage.mass = 2.0;
  p.stage.damping = 20.0;
  p.llc = control::PdGains::uniform(3e4, 350.0, 20.0);
  p.contact.default_stiffness = 1000.0;
  p.contact.damping = 5.0;
  p.contact.probe_radius = 0.003;
  p.sensor_bias_W = Vec3::Zero();
  p.sensor_noise_std = 0.005;
  return p;
}

control::SlaveControllerParams default_slave_controller_params() noexcept {
  control::SlaveControllerParams c = control::SlaveControllerParams::scalar_rr(20.0);
  c.admittance_gain = 0.02;
  c.force_integral_gain = 0.002;
  c.force_integral_limit = 0.2;
  c.velocity_limit = 0.05;
  c.force_limit = 2.0;
  c.max_following_error = 0.0005;
  return c;
}

SlaveEmulator::SlaveEmulator(const SlaveEmulatorConfig& config,
                             const sim::SurfaceContact& environment)
    : config_(config),
      model_(config.seed, config.controller, environment),
      fault_rng_(config.fault_seed) {
  if (!(config.rate > 0.0) || !std::isfinite(config.rate))
    throw std::invalid_argument("slave emulator: rate must be a positive number of Hz");
  if (!(config.command_watchdog > 0.0) || !std::isfinite(config.command_watchdog))
    throw std::invalid_argument("slave emulator: command_watchdog must be a positive time in s");
  if (!config.initial_position.allFinite())
    throw std::invalid_argument("slave emulator: initial_position must be finite");
  loss_.store(config.loss, std::memory_order_relaxed);
  corrupt_.store(config.corrupt, std::memory_order_relaxed);
}

SlaveEmulator::~SlaveEmulator() {
  stop_flood();
  stop();
}

bool SlaveEmulator::open(std::string& error) {
  if (!link_.open(config_.local, config_.allow_network, error)) return false;
  if (config_.has_peer) link_.set_peer(config_.peer);
  if (config_.has_send_to) {
    reply_to_ = config_.send_to;
    have_reply_to_ = true;
  }
  return true;
}

namespace {
uint64_t pack_endpoint(const devio::Endpoint& e) noexcept {
  return ((static_cast<uint64_t>(e.address) << 16) | e.port) + 1;
}
devio::Endpoint unpack_endpoint(uint64_t v) noexcept {
  --v;
  return devio::Endpoint{static_cast<uint32_t>(v >> 16), static_cast<uint16_t>(v & 0xffffu)};
}
}  // namespace

bool SlaveEmulator::start_hijack(const Vec3& offset, const Vec3& force, std::string& error) {
  if (hijacking_.load()) return true;
  if (!hijack_.open(devio::Endpoint{config_.local.address, 0}, config_.allow_network, error)) return false;
  hijack_offset_ = offset;
  hijack_force_ = force;
  hijacking_.store(true, std::memory_order_release);
  return true;
}

bool SlaveEmulator::start_flood(double rate, std::string& error) {
  if (flooding_.load() || !(rate > 0.0)) return false;
  if (!flood_link_.open(devio::Endpoint{config_.local.address, 0}, config_.allow_network, error))
    return false;
  flooding_.store(true);
  flood_thread_ = std::thread([this, rate] {
    using clock = std::chrono::steady_clock;
    // A forged state, valid in every check but the sender's: whoever reads
    // it must look at it to refuse it.
    slave_wire::StatePacket forged;
    forged.sequence = 0x40000000u;
    forged.position[2] = -0.05;
    forged.force[2] = 3.0;
    forged.status = slave_wire::kStatusEnabled | slave_wire::kStatusHomed;
    slave_wire::PacketBytes bytes;
    const auto t0 = clock::now();
    auto next = t0;
    uint64_t sent = 0;
    while (flooding_.load(std::memory_order_relaxed)) {
      const double t = std::chrono::duration<double>(clock::now() - t0).count();
      const uint64_t due = static_cast<uint64_t>(rate * t);
      const uint64_t to = state_to_.load(std::memory_order_relaxed);
      for (uint64_t k = 0; to != 0 && sent < due && k < static_cast<uint64_t>(rate); ++k) {
        ++forged.sequence;
        slave_wire::encode(forged, bytes);
        flood_link_.send_to(unpack_endpoint(to), bytes);
        ++sent;
      }
      flood_sent_.store(sent, std::memory_order_relaxed);
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
  });
  return true;
}

void SlaveEmulator::stop_flood() {
  if (!flooding_.exchange(false)) return;
  if (flood_thread_.joinable()) flood_thread_.join();
}

bool SlaveEmulator::lose(double fraction) noexcept {
  return fraction > 0.0 && fault_rng_.uniform() < fraction;
}

control::SlaveSetpoint SlaveEmulator::setpoint_of(const slave_wire::CommandPacket& c) noexcept {
  const Vec3 x(c.x_des[0], c.x_des[1], c.x_des[2]);
  const Vec3 v(c.v_des[0], c.v_des[1], c.v_des[2]);
  switch (c.mode) {
    case slave_wire::Mode::kServoCp:
      return control::SlaveSetpoint::motion(x, v);
    case slave_wire::Mode::kAdmittance:
      return control::SlaveSetpoint::admittance(x, v, Vec3(c.n_d[0], c.n_d[1], c.n_d[2]), c.f_des,
                                                c.admittance_gain);
    case slave_wire::Mode::kHold:
      break;
  }
  return control::SlaveSetpoint{};  // hold
}

void SlaveEmulator::start_model() noexcept {
  if (started_) return;
  model_.start(config_.initial_position);
  started_ = true;
}

void SlaveEmulator::advance_and_send(double tau) noexcept {
  start_model();
  n_.steps.fetch_add(1, std::memory_order_relaxed);
  model_.advance_to(tau, /*motors_on=*/true, config_.model);
  model_.sample_sensor(config_.model);

  slave_wire::StatePacket s;
  s.sequence = next_state_sequence_;
  s.command_sequence = have_command_ ? last_sequence_ : 0;
  s.t_slave = tau;
  const Vec3& p = model_.stage().p_WT();
  const Vec3& v = model_.stage().v_WT_W();
  const Vec3& f = model_.measured_force_W();
  for (int k = 0; k < 3; ++k) {
    s.position[k] = p[k];
    s.velocity[k] = v[k];
    s.force[k] = f[k];
  }
  // As receive_and_command will decide at this tau, unless a command comes.
  const bool holding = have_command_ && tau - tau_last_command_ > config_.command_watchdog;
  s.status = slave_wire::kStatusEnabled | slave_wire::kStatusHomed;
  if (have_command_) s.status |= slave_wire::kStatusCommandValid;
  if (holding || !have_command_) s.status |= slave_wire::kStatusWatchdog;
  if ((model_.last_output().flags & (control::kOverForce | control::kForceLimited)) != 0)
    s.status |= slave_wire::kStatusForceLimit;
  s.mode = holding || !have_command_ ? slave_wire::Mode::kHold : command_.mode;
  {
    std::lock_guard<std::mutex> lock(observed_mutex_);
    observed_state_ = s;
  }

  const bool silent = silent_.load(std::memory_order_relaxed) ||
                      (config_.silent_after >= 0.0 && tau >= config_.silent_after);
  if (silent || !have_reply_to_) {
    n_.silent_steps.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  ++next_state_sequence_;
  slave_wire::PacketBytes bytes;
  slave_wire::encode(s, bytes);
  if (lose(loss_.load(std::memory_order_relaxed))) {
    n_.states_lost.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (lose(corrupt_.load(std::memory_order_relaxed))) {
    // A bit of fields 3..22 (past the header, before the checksum): the
    // receiver must see a bad checksum.
    const uint64_t r = fault_rng_.next_u64();
    const std::size_t byte = 24 + static_cast<std::size_t>(r % (slave_wire::kPacketBytes - 32));
    bytes[byte] ^= static_cast<std::byte>(1u << ((r >> 32) % 8));
    n_.states_corrupted.fetch_add(1, std::memory_order_relaxed);
  }
  if (link_.send_to(reply_to_, bytes)) n_.states_sent.fetch_add(1, std::memory_order_relaxed);
  state_to_.store(pack_endpoint(reply_to_), std::memory_order_relaxed);
  if (far_future_.load(std::memory_order_relaxed) > 0) {
    far_future_.fetch_sub(1, std::memory_order_relaxed);
    slave_wire::StatePacket forged = s;
    forged.sequence = s.sequence + 0x7fffffffu;
    forged.position[2] -= 0.05;
    slave_wire::encode(forged, bytes);
    if (link_.send_to(reply_to_, bytes)) far_future_sent_.fetch_add(1, std::memory_order_relaxed);
  }
  if (hijacking_.load(std::memory_order_acquire)) {
    // The forger: the stage moved, a force on the tool, a sequence ahead of
    // the real one, every step, from its own port.
    slave_wire::StatePacket forged = s;
    forged.sequence = s.sequence + 10;
    for (int k = 0; k < 3; ++k) {
      forged.position[k] += hijack_offset_[k];
      forged.force[k] = hijack_force_[k];
    }
    slave_wire::encode(forged, bytes);
    if (hijack_.send_to(reply_to_, bytes)) hijack_sent_.fetch_add(1, std::memory_order_relaxed);
    std::array<std::byte, slave_wire::kPacketBytes + 1> buf;
    std::size_t n = 0;
    for (int i = 0; i < kMaxDrain && hijack_.receive(buf, n, 1) != devio::UdpLink::Received::kNothing; ++i)
      hijack_received_.fetch_add(1, std::memory_order_relaxed);
  }
}

bool SlaveEmulator::receive_and_command(double tau, bool require_command) noexcept {
  start_model();
  // After a silence longer than the watchdog the sender may have
  // restarted: its first command is taken whatever its sequence.
  bool accept_any = !have_command_ || tau - tau_last_command_ > config_.command_watchdog;
  bool got = false;
  std::array<std::byte, slave_wire::kPacketBytes + 1> buf;
  for (int i = 0; i < kMaxDrain; ++i) {
    std::size_t n = 0;
    const devio::UdpLink::Received r = link_.receive(buf, n, /*keep_spare=*/1);
    if (r == devio::UdpLink::Received::kNothing) break;
    if (r == devio::UdpLink::Received::kRejected) continue;
    if (lose(loss_.load(std::memory_order_relaxed))) {
      n_.commands_lost.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    slave_wire::CommandPacket c;
    const slave_wire::DecodeResult d = slave_wire::decode(std::span<const std::byte>(buf.data(), n), c);
    if (!d) {
      link_.counters().count(d.reason);
      continue;
    }
    if (!accept_any && !slave_wire::sequence_after(c.sequence, last_sequence_)) {
      link_.counters().count(devio::Reject::kSequence);
      continue;
    }
    accept_any = false;
    command_ = c;
    last_sequence_ = c.sequence;
    have_command_ = true;
    tau_last_command_ = tau;
    if (!config_.has_send_to) {
      reply_to_ = link_.last_sender();
      have_reply_to_ = true;
    }
    got = true;
    n_.commands_applied.fetch_add(1, std::memory_order_relaxed);
  }
  if (got) {
    std::lock_guard<std::mutex> lock(observed_mutex_);
    observed_command_ = command_;
    observed_has_command_ = true;
  } else if (require_command) {
    return false;
  }

  const bool hold = !have_command_ || tau - tau_last_command_ > config_.command_watchdog;
  // A trip is the watchdog changing what the slave does: after a hold
  // (vfix's last word on a normal stop) the slave was holding already.
  if (hold && have_command_ && !holding_.load(std::memory_order_relaxed) &&
      command_.mode != slave_wire::Mode::kHold)
    n_.watchdog_trips.fetch_add(1, std::memory_order_relaxed);
  holding_.store(hold && have_command_, std::memory_order_relaxed);
  model_.command(tau, hold ? control::SlaveSetpoint{} : setpoint_of(command_));
  return got;
}

void SlaveEmulator::start() {
  if (thread_.joinable()) return;
  stop_.store(false, std::memory_order_relaxed);
  thread_ = std::thread([this] {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const auto period = std::chrono::duration_cast<clock::duration>(
        std::chrono::duration<double>(1.0 / config_.rate));
    auto next = t0;
    while (!stop_.load(std::memory_order_relaxed)) {
      step(std::chrono::duration<double>(clock::now() - t0).count());
      next += period;
      const auto now = clock::now();
      // Behind by more than a period (a loaded machine): do not run a burst
      // of steps to catch up; the stage integrates the real gap anyway.
      if (next < now - period) next = now;
      std::this_thread::sleep_until(next);
    }
  });
}

void SlaveEmulator::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_relaxed);
  thread_.join();
}

bool SlaveEmulator::has_command() const {
  std::lock_guard<std::mutex> lock(observed_mutex_);
  return observed_has_command_;
}

slave_wire::CommandPacket SlaveEmulator::last_command() const {
  std::lock_guard<std::mutex> lock(observed_mutex_);
  return observed_command_;
}

slave_wire::StatePacket SlaveEmulator::last_state() const {
  std::lock_guard<std::mutex> lock(observed_mutex_);
  return observed_state_;
}

SlaveEmulatorCounters SlaveEmulator::counters() const {
  SlaveEmulatorCounters c;
  c.steps = n_.steps.load(std::memory_order_relaxed);
  c.commands_applied = n_.commands_applied.load(std::memory_order_relaxed);
  c.commands_lost = n_.commands_lost.load(std::memory_order_relaxed);
  c.states_sent = n_.states_sent.load(std::memory_order_relaxed);
  c.states_lost = n_.states_lost.load(std::memory_order_relaxed);
  c.states_corrupted = n_.states_corrupted.load(std::memory_order_relaxed);
  c.silent_steps = n_.silent_steps.load(std::memory_order_relaxed);
  c.watchdog_trips = n_.watchdog_trips.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < static_cast<std::size_t>(devio::Reject::kCount); ++i)
    c.rejected[i] = link_.counters().rejected[i].load(std::memory_order_relaxed);
  c.hijack_sent = hijack_sent_.load(std::memory_order_relaxed);
  c.hijack_received = hijack_received_.load(std::memory_order_relaxed);
  c.far_future_sent = far_future_sent_.load(std::memory_order_relaxed);
  c.flood_sent = flood_sent_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace vfix::emulate
