#include "emulate/mtm_emulator.hpp"

#include "devio/streamer_json_writer.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

namespace vfix::emulate {

namespace {

// The dVRK's arm loop: the law is evaluated at this rate.
constexpr double kArmRate = 1500.0;  // Hz

bool same_state(const devio::OperatingStateMessage& a, const devio::OperatingStateMessage& b) noexcept {
  return a.state == b.state && a.is_homed == b.is_homed && a.is_busy == b.is_busy;
}

double steady_now() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

sim::MasterArmParams MtmEmulatorOptions::default_arm_params() noexcept {
  // sim_master's defaults (see its schema for the reasons).
  sim::MasterArmParams p;
  p.mass = 0.25;
  p.damping = 0.5;
  p.max_force = 20.0;  // the actuators; vfix's limit is the plugin's max_force
  p.hand.stiffness = 300;
  p.hand.damping = 5;
  p.hand.delay = 0.15;
  p.hand.tremor_rms = 5e-5;
  p.hand.tremor_frequency = 10;
  p.hand.trajectory.kind = sim::TrajectoryKind::kHold;
  p.hand.trajectory.radius = 0.02;
  p.hand.trajectory.period = 4;
  return p;
}

MtmEmulator::MtmEmulator(MtmEmulatorOptions options)
    : o_(std::move(options)),
      destination_(o_.destination),
      arm_(o_.seed),
      rng_(o_.seed ^ 0x9e37u),
      resend_rng_(o_.seed ^ 0x5e5du) {
  state_.state = o_.start_homed ? devio::OperatingState::kEnabled : devio::OperatingState::kDisabled;
  state_.is_homed = o_.start_homed;
  queued_state_ = state_;
}

MtmEmulator::~MtmEmulator() {
  stop_flood();
  stop();
  close_ros();
}

bool MtmEmulator::open_ros(const MtmRosOptions& options, std::string& error) {
  if (!ros_) ros_ = std::make_unique<MtmRosSubscriber>();
  const bool ok = ros_->open(
      options, [this](const double f[3], const double*) { take_wrench(f); },
      [this](bool absolute) { take_flag(absolute); },
      [this](const std::string& name) {
        const bool taken = command_state(name);
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.ros_state_commands;
        if (!taken) ++counters_.ros_state_commands_refused;
      },
      error);
  if (!ok) return false;
  // The bridge publishes operating_state on each change (an event, not a
  // stream), and the console its pedals as they are pressed.
  set_state_listener([this](const devio::OperatingStateMessage& s) { publish_state(s); });
  set_press_listener([this](std::string_view pedal, bool pressed) {
    if (ros_open_.load(std::memory_order_acquire)) ros_->publish_button(std::string(pedal), pressed ? 1 : 0);
  });
  ros_open_.store(true, std::memory_order_release);
  publish_state(operating_state());  // what a console publishes when it starts
  return true;
}

void MtmEmulator::publish_state(const devio::OperatingStateMessage& s) {
  if (!ros_open_.load(std::memory_order_acquire)) return;
  static constexpr const char* kNames[] = {"UNDEFINED", "DISABLED", "ENABLED", "PAUSED", "FAULT"};
  ros_->publish_operating_state(kNames[static_cast<int>(s.state)], s.is_homed, s.is_busy);
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.ros_operating_states;
}

void MtmEmulator::close_ros() {
  ros_open_.store(false, std::memory_order_release);
  if (ros_) ros_->close();
}

void MtmEmulator::take_wrench(const double force[3]) {
  std::lock_guard<std::mutex> lock(mutex_);
  // mtsIntuitiveResearchKitArm::body_servo_cf: only when the arm is ready;
  // it leaves impedance mode.
  if (state_.state == devio::OperatingState::kEnabled && state_.is_homed) {
    control_ = MtmControl::kWrench;
    wrench_ = Vec3(force[0], force[1], force[2]);
    if (!wrench_.allFinite()) wrench_ = Vec3::Zero();
    ++counters_.servo_cf;
  } else {
    ++counters_.ignored;
  }
}

void MtmEmulator::take_flag(bool absolute) {
  std::lock_guard<std::mutex> lock(mutex_);
  cf_absolute_ = absolute;
  ++counters_.cf_flags;
}

bool MtmEmulator::open(std::string& error) { return link_.open(o_.local, o_.allow_network, error); }

void MtmEmulator::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

void MtmEmulator::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

void MtmEmulator::run() {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(o_.period));
  auto next = clock::now();
  while (running_.load(std::memory_order_acquire)) {
    step();
    next += period;
    const auto now = clock::now();
    // A stalled machine: skip the missed periods rather than burst.
    if (next < now) next = now;
    std::this_thread::sleep_until(next);
  }
}

void MtmEmulator::step() {
  bool changed = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = steady_now();
    if (!started_) {
      t_origin_ = now;
      arm_.start(o_.arm_params);
      started_ = true;
    }
    step_locked(now - t_origin_);
    note_state_locked();
    changed = !state_queue_.empty();
  }
  if (changed) notify_state();
}

void MtmEmulator::note_state_locked() {
  if (same_state(state_, queued_state_)) return;
  queued_state_ = state_;
  state_queue_.push_back(state_);
}

void MtmEmulator::notify_state() {
  // A listener that changes the state itself (command_state from inside
  // it): the delivery under way on this thread drains that change too.
  thread_local bool delivering = false;
  if (delivering) return;
  // listener_mutex_ first, so that two threads deliver in queue order.
  std::lock_guard<std::mutex> order(listener_mutex_);
  delivering = true;
  struct Done {
    bool& d;
    ~Done() { d = false; }
  } done{delivering};
  while (true) {
    devio::OperatingStateMessage s;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (state_queue_.empty()) return;
      s = state_queue_.front();
      state_queue_.pop_front();
    }
    if (state_listener_) state_listener_(s);
  }
}

void MtmEmulator::set_state_listener(std::function<void(const devio::OperatingStateMessage&)> listener) {
  std::lock_guard<std::mutex> order(listener_mutex_);
  state_listener_ = std::move(listener);
}

void MtmEmulator::set_press_listener(std::function<void(std::string_view, bool)> listener) {
  std::lock_guard<std::mutex> order(listener_mutex_);
  press_listener_ = std::move(listener);
}

bool MtmEmulator::command_state(std::string_view name) {
  bool ok = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ok = command_state_locked(name);
    note_state_locked();
  }
  notify_state();
  return ok;
}

bool MtmEmulator::command_state_locked(std::string_view name) {
  ++counters_.state_commands;
  using devio::OperatingState;
  using devio::StateCommand;
  StateCommand c{};
  const bool known = devio::state_command_from_name(name, c);
  // prmOperatingState::ValidCommand (cisst fe84bf0).
  bool valid = false;
  if (known) {
    switch (state_.state) {
      case OperatingState::kDisabled:
        valid = c == StateCommand::kEnable || c == StateCommand::kDisable || c == StateCommand::kUnhome;
        break;
      case OperatingState::kEnabled:
        valid = c != StateCommand::kResume;
        break;
      case OperatingState::kPaused:
        valid = c == StateCommand::kDisable || c == StateCommand::kPause || c == StateCommand::kResume ||
                c == StateCommand::kUnhome;
        break;
      case OperatingState::kFault:
        valid = c == StateCommand::kEnable || c == StateCommand::kDisable || c == StateCommand::kUnhome;
        break;
      case OperatingState::kUndefined:
        break;
    }
  }
  if (!valid) {
    ++counters_.state_commands_refused;
    return false;
  }
  switch (c) {
    case StateCommand::kEnable:
      state_.state = OperatingState::kEnabled;
      break;
    case StateCommand::kDisable:
      state_.state = OperatingState::kDisabled;
      state_.is_busy = false;  // homing, if any, stops with the power
      homed_at_ = -1.0;
      break;
    case StateCommand::kHome:
      // Homing moves the arm: busy for a while, then homed.
      state_.is_busy = true;
      state_.is_homed = false;
      homed_at_ = t_now_ + o_.homing_time;
      break;
    case StateCommand::kUnhome:
      state_.is_homed = false;
      break;
    case StateCommand::kPause:
      state_.state = OperatingState::kPaused;
      break;
    case StateCommand::kResume:
      state_.state = OperatingState::kEnabled;
      break;
  }
  return true;
}

void MtmEmulator::console_home() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Power On, then Home: what the console's buttons do, whatever the
    // arm's state (the console clears a fault on Power On).
    state_.state = devio::OperatingState::kEnabled;
    state_.is_busy = true;
    state_.is_homed = false;
    homed_at_ = t_now_ + o_.homing_time;
    note_state_locked();
  }
  notify_state();
}

void MtmEmulator::step_locked(double tau_end) {
  ++counters_.periods;
  t_now_ = tau_end;
  // mtsSocketStreamer::Run sends first, then reads.
  send_locked();
  receive_locked();
  if (homed_at_ >= 0.0 && tau_end >= homed_at_) {
    state_.is_homed = true;
    state_.is_busy = false;
    homed_at_ = -1.0;
  }
  const bool applying = state_.state == devio::OperatingState::kEnabled && state_.is_homed;
  double arm_end = tau_end;
  if (o_.grasp_on_command) {
    if (!grasped_) {
      if (counters_.servo_ci == 0 && counters_.servo_cf == 0) {
        f_applied_ = Vec3::Zero();  // nobody holds the handle yet: the arm rests
        return;
      }
      grasped_ = true;
      grasp_at_ = tau_end;
      arm_.start(o_.arm_params);
      tau_ = 0.0;
    }
    arm_end = tau_end - grasp_at_;
  }
  // The arm's loop runs the law at 1.5 kHz on the pose of each step.
  const double h = 1.0 / kArmRate;
  while (tau_ < arm_end) {
    const double t_next = tau_ + h < arm_end ? tau_ + h : arm_end;
    // The user's wrench is in body axes unless the orientation flag is
    // set; this arm's tool axes are its base axes (measured_cp's rotation
    // is the identity), so both give the same force here.
    const Vec3 f = control_ == MtmControl::kImpedance ? devio::impedance_force(ci_, arm_.p_WT(), arm_.v_WT_W())
                                                      : wrench_;
    f_applied_ = applying ? f : Vec3::Zero();
    const double n = f_applied_.norm();
    if (n > f_max_) f_max_ = n;
    arm_.advance_to(t_next, f_applied_, o_.arm_params);
    tau_ = t_next;
  }
}

void MtmEmulator::receive_locked() {
  // char buffer[1024], NUL at the length read: 1023 bytes of JSON at most.
  std::byte buffer[devio::kMaxDatagram + 1];
  for (int guard = 0; guard < 1000; ++guard) {
    std::size_t n = 0;
    const auto r = link_.receive(buffer, n, 1);
    if (r == devio::UdpLink::Received::kNothing) break;
    if (r == devio::UdpLink::Received::kRejected) {
      // Oversize (or a socket error): the sender still spoke last.
      continue;
    }
    destination_ = link_.last_sender();
    if (loss_ > 0.0 && rng_.uniform() < loss_) {
      ++counters_.lost;
      continue;
    }
    ++counters_.received;
    devio::ClientMessage m;
    devio::ParseError e;
    const std::string_view text(reinterpret_cast<const char*>(buffer), n);
    if (!devio::parse_client_datagram(text, m, e)) {
      if (e.reason == devio::Reject::kValue)
        ++counters_.rejected_value;
      else
        ++counters_.rejected_malformed;
      continue;
    }
    apply_locked(m);
  }
  counters_.rejected_oversize = link_.counters().count_of(devio::Reject::kOversize);
  // Whatever reaches the second sender: commands vfix would have sent the
  // forger (none, when it is pinned to the streamer).
  for (int guard = 0; hijacking_ && guard < 1000; ++guard) {
    std::size_t n = 0;
    const auto r = hijack_.receive(buffer, n, 1);
    if (r == devio::UdpLink::Received::kNothing) break;
    ++counters_.hijack_received;
  }
}

void MtmEmulator::apply_locked(const devio::ClientMessage& m) {
  if (m.has_state_command) {
    // What a stock streamer does with it: mtsStdString reads nothing from
    // JSON, so the arm's state_command runs with '' and the arm refuses it
    // ("'' doesn't seem to be a valid state_command").
    ++counters_.streamer_state_commands;
    command_state_locked("");
  }
  if (m.has_servo_cf) {
    // prmForceCartesianSet reads nothing either: the arm takes a zero
    // wrench, in its user-wrench mode (only when ready, as body_servo_cf).
    if (state_.state == devio::OperatingState::kEnabled && state_.is_homed) {
      control_ = MtmControl::kWrench;
      wrench_ = Vec3::Zero();
      ++counters_.servo_cf;
    } else {
      ++counters_.ignored;
    }
  }
  if (m.has_servo_ci) {
    // The arm takes servo_ci only when ready, and keeps it until the next.
    if (state_.state == devio::OperatingState::kEnabled && state_.is_homed) {
      ci_ = m.servo_ci;
      if (ci_ == devio::zero_impedance()) {
        if (!ci_zero_) zero_since_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            std::chrono::steady_clock::now().time_since_epoch())
                                            .count();
        ci_zero_ = true;
      } else {
        ci_zero_ = false;
      }
      // mtsIntuitiveResearchKitArm::servo_ci: impedance mode, and the
      // orientation flag set as a side effect.
      control_ = MtmControl::kImpedance;
      cf_absolute_ = true;
      ++counters_.servo_ci;
    } else {
      ++counters_.ignored;
    }
  }
}

void MtmEmulator::send_datagram_locked(const char* data, std::size_t n, bool lossy) {
  if (n == 0) return;
  if (lossy && loss_ > 0.0 && rng_.uniform() < loss_) {
    ++counters_.lost;
    return;
  }
  if (link_.send_to(destination_, std::as_bytes(std::span<const char>(data, n)))) ++counters_.sent;
}

void MtmEmulator::send_locked() {
  if (silent_ || !link_.is_open()) return;
  const std::string reference = o_.arm + "_base";
  char buf[2048];
  devio::PoseMessage pose;
  store_identity(pose.R);
  store(arm_.p_WT(), pose.p);
  pose.timestamp = t_now_;  // the component's clock: monotonic, as cisst's
  pose.valid = true;
  // One fault per datagram, so that each is counted for what it is.
  bool faulted = false;
  const bool pending = stale_ > 0 || repeat_ > 0 || out_of_range_ > 0 || nan_ > 0 || inf_ > 0 ||
                       corrupt_ > 0 || oversize_ > 0;
  // The stock streamer under load: this period's measured_cp is the last
  // one again, byte for byte (drawn every period, so that the draws do not
  // depend on the faults asked for).
  const bool resend = o_.resend_rate > 0.0 && resend_rng_.uniform() < o_.resend_rate;
  if (resend && !pending && !last_cp_.empty()) {
    ++counters_.resent;
    send_datagram_locked(last_cp_.data(), last_cp_.size());
    faulted = true;
  }
  if (!faulted && (stale_ > 0 || repeat_ > 0)) {
    // An old sample, as a network that reorders datagrams delivers one.
    pose.timestamp = stale_ > 0 ? last_stamp_ - 0.5 : last_stamp_;
    pose.p[0] += 0.1;
    --(stale_ > 0 ? stale_ : repeat_);
    faulted = true;
  } else if (!faulted) {
    last_stamp_ = pose.timestamp;
  }
  if (!faulted && out_of_range_ > 0) {
    --out_of_range_;
    pose.p[0] = 50.0;
    faulted = true;
  }
  if (!faulted && nan_ > 0) {
    // cisst writes a NaN as null.
    --nan_;
    pose.p[0] = std::numeric_limits<double>::quiet_NaN();
    faulted = true;
  }
  if (!faulted && inf_ > 0) {
    --inf_;
    pose.p[1] = std::numeric_limits<double>::infinity();
    faulted = true;
  }
  std::size_t n = 0;
  if (!resend || pending || last_cp_.empty())
    n = devio::write_measured_cp(pose, o_.arm, reference, std::span<char>(buf, devio::kMaxDatagram));
  // What a re-send repeats: the last genuine one.
  if (!faulted && n > 0) last_cp_.assign(buf, n);
  if (!faulted && corrupt_ > 0 && n > 10) {
    faulted = true;
    --corrupt_;
    n = n / 2;  // cut mid-object
  }
  if (!faulted && oversize_ > 0 && n > 0) {
    --oversize_;
    // Valid JSON, too long: {"measured_cp":{...},"pad":"xxxx..."}
    std::size_t m = n - 2;  // before "}\n"
    const char* pad = ",\"pad\":\"";
    std::memcpy(buf + m, pad, std::strlen(pad));
    m += std::strlen(pad);
    while (m < 1500) buf[m++] = 'x';
    buf[m++] = '"';
    buf[m++] = '}';
    n = m;
  }
  send_datagram_locked(buf, n);
  if (far_future_ > 0) {
    // An extra sample, beside the genuine one: taking it would move the
    // arm by 5 cm in vfix's view, and lock the real ones out as stale.
    devio::PoseMessage forged = pose;
    forged.p[2] -= 0.05;
    forged.valid = true;
    forged.timestamp = far_future_ % 2 == 0 ? 1e9 : 1e308;
    --far_future_;
    const std::size_t m =
        devio::write_measured_cp(forged, o_.arm, reference, std::span<char>(buf, devio::kMaxDatagram));
    if (m > 0 && link_.send_to(destination_, std::as_bytes(std::span<const char>(buf, m))))
      ++counters_.far_future_sent;
  }
  if (hijacking_) {
    // The forger: the arm's pose moved, a Timestamp ahead of the real one,
    // every period, from its own port.
    devio::PoseMessage forged;
    store_identity(forged.R);
    store(Vec3(arm_.p_WT() + hijack_offset_), forged.p);
    forged.timestamp = t_now_ + 1000.0;
    forged.valid = true;
    const std::size_t m =
        devio::write_measured_cp(forged, o_.arm, reference, std::span<char>(buf, devio::kMaxDatagram));
    if (m > 0 && hijack_.send_to(destination_, std::as_bytes(std::span<const char>(buf, m))))
      ++counters_.hijack_sent;
  }
  devio::TwistMessage twist;
  store(arm_.v_WT_W(), twist.v);
  twist.valid = true;
  n = devio::write_measured_cv(twist, tau_, o_.arm, reference, std::span<char>(buf, devio::kMaxDatagram));
  send_datagram_locked(buf, n);
  // As the dVRK's arm sends it (golden os_*.dgram): AutomaticTimestamp
  // left true, Timestamp 0.0, SubState "HOMING" while it homes.
  n = devio::write_operating_state(state_, homed_at_ >= 0.0 ? "HOMING" : "", 0.0, true,
                                   std::span<char>(buf, devio::kMaxDatagram));
  send_datagram_locked(buf, n);
}

int64_t MtmEmulator::zero_since_ns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ci_zero_ ? zero_since_ns_ : 0;
}

devio::CartesianImpedance MtmEmulator::impedance() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ci_;
}
Vec3 MtmEmulator::applied_force() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return f_applied_;
}
double MtmEmulator::max_applied_force() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return f_max_;
}
void MtmEmulator::reset_max_force() {
  std::lock_guard<std::mutex> lock(mutex_);
  f_max_ = 0.0;
}
Vec3 MtmEmulator::position() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return arm_.p_WT();
}
Vec3 MtmEmulator::wrench() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wrench_;
}
MtmControl MtmEmulator::control() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return control_;
}
bool MtmEmulator::cf_orientation_absolute() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cf_absolute_;
}
devio::OperatingStateMessage MtmEmulator::operating_state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}
MtmEmulatorCounters MtmEmulator::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  MtmEmulatorCounters c = counters_;
  c.flood_sent = flood_sent_.load(std::memory_order_relaxed);
  return c;
}
void MtmEmulator::set_operating_state(devio::OperatingState s, bool homed) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_.state = s;
    state_.is_homed = homed;
    state_.is_busy = false;
    homed_at_ = -1.0;
    note_state_locked();
  }
  notify_state();
}
void MtmEmulator::inf_next(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  inf_ = n;
}
void MtmEmulator::set_loss(double fraction) {
  std::lock_guard<std::mutex> lock(mutex_);
  loss_ = fraction;
}
void MtmEmulator::set_silent(bool silent) {
  std::lock_guard<std::mutex> lock(mutex_);
  silent_ = silent;
}
void MtmEmulator::corrupt_next(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  corrupt_ = n;
}
void MtmEmulator::oversize_next(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  oversize_ = n;
}
void MtmEmulator::stale_next(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  stale_ = n;
}
void MtmEmulator::repeat_next(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  repeat_ = n;
}
void MtmEmulator::nan_next(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  nan_ = n;
}
void MtmEmulator::out_of_range_next(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  out_of_range_ = n;
}
void MtmEmulator::press(std::string_view pedal, bool pressed) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    char buf[64];
    // Every dVRK button interface names its event "Button", and
    // prmEventButton has no JSON: press and release are the same datagram.
    const std::size_t n = devio::write_button("Button", std::span<char>(buf, sizeof buf));
    // A write-event goes out at once, not at the period.
    if (!silent_) send_datagram_locked(buf, n);
  }
  // Called unlocked (a copy), so that it may call the emulator back.
  std::function<void(std::string_view, bool)> listener;
  {
    std::lock_guard<std::mutex> order(listener_mutex_);
    listener = press_listener_;
  }
  if (listener) listener(pedal, pressed);
}

bool MtmEmulator::start_hijack(const Vec3& offset, std::string& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!hijacking_ && !hijack_.open(devio::Endpoint{o_.local.address, 0}, o_.allow_network, error))
    return false;
  hijack_offset_ = offset;
  hijacking_ = true;
  return true;
}

void MtmEmulator::stop_hijack() {
  std::lock_guard<std::mutex> lock(mutex_);
  hijacking_ = false;
  hijack_.close();
}

devio::Endpoint MtmEmulator::hijack_local() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return hijack_.local();
}

void MtmEmulator::far_future_next(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  far_future_ = n;
}

bool MtmEmulator::start_flood(double rate, const devio::Endpoint& to, std::string& error) {
  if (flooding_.load() || !(rate > 0.0)) return false;
  auto link = std::make_shared<devio::UdpLink>();
  if (!link->open(devio::Endpoint{o_.local.address, 0}, o_.allow_network, error)) return false;
  // One forged datagram, sent again and again: a valid measured_cp, so
  // that whoever reads it must parse it to refuse it.
  devio::PoseMessage forged;
  forged.p[2] = -0.05;
  forged.timestamp = 1e6;
  forged.valid = true;
  auto text = std::make_shared<std::string>(devio::kMaxDatagram, '\0');
  text->resize(devio::write_measured_cp(forged, o_.arm, o_.arm + "_base", std::span<char>(text->data(), text->size())));
  flooding_.store(true);
  flood_thread_ = std::thread([this, link, text, rate, to] {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    auto next = t0;
    uint64_t sent = 0;
    const auto bytes = std::as_bytes(std::span<const char>(text->data(), text->size()));
    while (flooding_.load(std::memory_order_relaxed)) {
      // What is owed by now, at most a second's worth at once.
      const double t = std::chrono::duration<double>(clock::now() - t0).count();
      const uint64_t due = static_cast<uint64_t>(rate * t);
      for (uint64_t k = 0; sent < due && k < static_cast<uint64_t>(rate); ++k) {
        link->send_to(to, bytes);  // a full buffer is the point: every attempt counts
        ++sent;
      }
      flood_sent_.store(sent, std::memory_order_relaxed);
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
  });
  return true;
}

void MtmEmulator::stop_flood() {
  if (!flooding_.exchange(false)) return;
  if (flood_thread_.joinable()) flood_thread_.join();
}

}  // namespace vfix::emulate
