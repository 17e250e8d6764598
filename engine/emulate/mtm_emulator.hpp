// A dVRK MTM behind its sawSocketStreamer, on loopback: what the dvrk_mtm
// plugin talks to in tests and under `vfix emulate mtm`.
//
// Like mtsSocketStreamer::Run, a periodic task that each period sends one
// datagram per read-command (measured_cp, measured_cv, operating_state) to
// its destination and reads every pending datagram into a 1024-byte buffer
// (so at most 1023 bytes of JSON: longer ones are refused and counted, where
// the real one would truncate them). Its destination starts as configured
// (the streamer's "ip"/"port") and becomes the sender of the last datagram
// received, as osaSocket's does.
//
// Behind it, the arm: engine/sim's MasterArm moved by a scripted hand (as
// sim_master runs it), with servo_ci applied through the
// osaCartesianImpedanceController law at the arm's 1.5 kHz, only while
// ENABLED and homed, and the last impedance kept for ever, as the dVRK does.
//
// As strict as a stock streamer (cisst fe84bf0, sawSocketStreamer 1.2.0;
// the golden files in tests/devices/dvrk_mtm/golden/dvrk-wire), by default:
// - every datagram in cisst's number format (devio/streamer_json_writer);
// - a state_command over the streamer reaches the arm as '' (cisst reads
//   no JSON into a std::string) and is refused, counted in
//   state_commands_refused; a body/servo_cf sets nothing (zero wrench);
// - every button event is {"Button":null}, press and release alike;
// - a fraction of periods (resend_rate) re-sends the previous measured_cp
//   byte for byte, as the streamer does under load.
// What changes the arm's state is what the operator does at the console
// (start_homed, console_home) or a CRTK state command from another link
// (command_state: the lead's ROS side calls it).
//
// With open_ros (`vfix emulate mtm --ros`), the arm also takes
// /<arm>/body/servo_cf (WrenchStamped) and body/set_cf_orientation_absolute
// from ROS 1, as the dVRK's ROS bridge hands them to
// mtsIntuitiveResearchKitArm: a wrench switches the arm to its user-wrench
// mode, a servo_ci to its impedance mode, the last command wins (both only
// while ENABLED and homed), and a servo_ci also sets the orientation flag,
// as the dVRK's servo_ci does. The ROS callbacks run on their own thread.
//
// Attacks on the link (issue 17), from the emulator's own process: a
// second sender of forged measured_cp on another port of this host (the
// hijack; the commands it gets back are counted), far-future Timestamps in
// the streamer's own stream, and a flood of forged datagrams from another
// port on a thread of its own.
//
// Thread: the emulator runs its own thread between start() and stop() (and
// the flood its own between start_flood() and stop_flood()); every other
// member is thread-safe (a mutex: the emulator is no real-time code).
#pragma once

#include "devio/cartesian_impedance.hpp"
#include "devio/streamer_json.hpp"
#include "devio/udp_link.hpp"
#include "emulate/mtm_emulator_ros.hpp"
#include "sim/master_arm.hpp"
#include "sim/rng.hpp"

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

namespace vfix::emulate {

struct MtmEmulatorOptions {
  std::string arm = "MTMR";  // MovingFrame; ReferenceFrame is arm + "_base"
  // Where the streamer sends (its config's "ip" and "port": vfix's port).
  devio::Endpoint destination{0x7f000001u, 48055};
  // The streamer's own socket; port 0: ephemeral, as osaSocket's.
  devio::Endpoint local{0x7f000001u, 0};
  bool allow_network = false;
  double period = 0.001;  // s, the task's Period
  // The arm under the hand (sim_master's defaults).
  sim::MasterArmParams arm_params = default_arm_params();
  uint64_t seed = 1;
  // The operator pressed Power On, then Home, at the dVRK console before
  // vfix came: ENABLED and homed at start. false: a freshly powered arm,
  // DISABLED and not homed.
  bool start_homed = false;
  // The hand grasps the handle at the first command taken (servo_ci or a
  // ROS wrench), and its trajectory starts then (until then the arm rests
  // where the trajectory begins): as sim_master's operator starts at the
  // session's first
  // sample, so that a script's `simulate` stand-in and this emulator move
  // in step. false: the hand moves from start().
  bool grasp_on_command = false;
  double homing_time = 0.05;  // s busy before is_homed
  // The fraction of periods whose measured_cp is the previous one again,
  // byte for byte (its Timestamp unmoved): what the stock streamer does
  // under load (a few per thousand). Drawn from its own Rng (seed).
  double resend_rate = 0.003;

  static sim::MasterArmParams default_arm_params() noexcept;
};

struct MtmEmulatorCounters {
  uint64_t periods = 0;
  uint64_t servo_ci = 0;       // impedances taken
  uint64_t servo_cf = 0;       // wrenches taken from ROS (body/servo_cf)
  uint64_t cf_flags = 0;       // body/set_cf_orientation_absolute messages
  uint64_t state_commands = 0;          // received, from the streamer or command_state
  uint64_t state_commands_refused = 0;  // of those, what the arm refused (every streamer one)
  uint64_t streamer_state_commands = 0; // of those, the ones that came over the streamer (as '')
  uint64_t resent = 0;                  // measured_cp re-sent unchanged (resend_rate)
  uint64_t ros_state_commands = 0;          // taken from /<arm>/state_command (open_ros)
  uint64_t ros_state_commands_refused = 0;  // of those, not valid in the arm's state
  uint64_t ros_operating_states = 0;        // /<arm>/operating_state messages published
  uint64_t ignored = 0;        // commands the arm's state refused (not enabled and homed)
  uint64_t lost = 0;           // datagrams dropped by the loss fault, both ways
  uint64_t rejected_malformed = 0, rejected_value = 0, rejected_oversize = 0;
  uint64_t sent = 0, received = 0;
  // The attacks: forged measured_cp the second sender sent, and datagrams
  // it got back (commands meant for the arm: 0 when vfix is pinned);
  // far-future measured_cp injected; flood datagrams sent.
  uint64_t hijack_sent = 0, hijack_received = 0, far_future_sent = 0, flood_sent = 0;
};

// What the arm applies: mtsIntuitiveResearchKitArm's m_cartesian_impedance
// (servo_ci) or the user's wrench (body/servo_cf).
enum class MtmControl : uint8_t { kImpedance, kWrench };

class MtmEmulator {
 public:
  explicit MtmEmulator(MtmEmulatorOptions options);
  ~MtmEmulator();
  MtmEmulator(const MtmEmulator&) = delete;
  MtmEmulator& operator=(const MtmEmulator&) = delete;

  // Bind the socket (before start). False with the reason.
  bool open(std::string& error);
  devio::Endpoint local() const noexcept { return link_.local(); }
  void start();
  void stop();
  // Speak the arm's ROS topics (link 2): state_command goes to
  // command_state, every change of state is published on operating_state
  // (the current one at once), every press() on the pedal's Joy topics.
  // It takes the state and press listeners for that. False with the reason.
  bool open_ros(const MtmRosOptions& options, std::string& error);
  void close_ros();
  // Publishers connected to /<arm>/body/servo_cf (0 without open_ros).
  unsigned ros_publishers() const { return ros_ ? ros_->publishers() : 0u; }
  // Subscribers to the pedal's Joy topics (0 without open_ros).
  unsigned ros_button_subscribers(const std::string& pedal) const {
    return ros_ ? ros_->button_subscribers(pedal) : 0u;
  }
  // One period, for a caller that drives the emulator itself (no thread).
  void step();

  // The impedance in force (the last servo_ci taken), the force the law
  // gives on the arm now, and the largest force norm it gave since
  // reset_max_force (every 1.5 kHz step counted).
  devio::CartesianImpedance impedance() const;
  // When the impedance in force became the zero one (steady_clock, ns: the
  // period that took the first zero servo_ci after a non-zero one), or 0
  // while the impedance in force is not zero.
  int64_t zero_since_ns() const;
  Vec3 applied_force() const;
  double max_applied_force() const;
  void reset_max_force();
  Vec3 position() const;
  // The last wrench taken from ROS (force, N), the mode the arm is in, and
  // its body/set_cf_orientation_absolute flag.
  Vec3 wrench() const;
  MtmControl control() const;
  bool cf_orientation_absolute() const;
  devio::OperatingStateMessage operating_state() const;
  MtmEmulatorCounters counters() const;
  // Hand-initiated state changes (a power loss, an e-stop, the operator
  // clearing a fault). Busy and any homing under way are dropped.
  void set_operating_state(devio::OperatingState s, bool homed);
  // The operator presses Power On, then Home, in the dVRK console: ENABLED
  // at once, busy for homing_time, then homed.
  void console_home();
  // [thread-safe] A CRTK state command (enable, disable, home, unhome,
  // pause, resume) from a link that can carry one (ROS 1), applied as
  // prmOperatingState::ValidCommand allows: DISABLED takes enable, disable,
  // unhome (not home); ENABLED enable, disable, pause, unhome, home;
  // PAUSED disable, pause, resume, unhome; FAULT enable, disable, unhome.
  // home keeps the arm busy for homing_time. False (and counted in
  // state_commands_refused) for any other command or name ("" included).
  bool command_state(std::string_view name);
  // [thread-safe] Called with the new operating state on every change, in
  // order, whatever made it (the emulator's thread: homing done; the
  // caller's thread: command_state, console_home, set_operating_state, a
  // streamer datagram). Never under the emulator's lock, so it may call
  // the emulator back (a state change it makes is delivered after it
  // returns, by the same delivery); it must not call set_state_listener.
  // Empty: none.
  void set_state_listener(std::function<void(const devio::OperatingStateMessage&)> listener);
  // [thread-safe] Called from press(), on the caller's thread, after the
  // datagram went out; it may call the emulator back.
  void set_press_listener(std::function<void(std::string_view pedal, bool pressed)> listener);

  // Faults. loss: the fraction of datagrams dropped, each way. silent: send
  // nothing (still reads). The next n measured_cp go out corrupted (cut
  // JSON), oversized (1500 bytes), or with a null (jsoncpp's NaN) in place
  // of a coordinate (a NaN written as cisst does), or 50 m away;
  // inf_next: +infinity in its place (cisst's 1e+9999).
  void set_loss(double fraction);
  void set_silent(bool silent);
  void corrupt_next(int n);
  void oversize_next(int n);
  void nan_next(int n);
  void out_of_range_next(int n);
  void inf_next(int n);
  // The next n measured_cp carry an older Timestamp (stale: reordered on the
  // way) or the last one sent again (repeated), 10 cm off where the arm is.
  void stale_next(int n);
  void repeat_next(int n);
  // [thread-safe] The operator presses (or releases) a pedal (vfix's name:
  // clutch, coag, ...): the stock streamer's {"Button":null}, the same
  // for both, goes out at once; then the press listener is called.
  void press(std::string_view pedal, bool pressed);

  // The hijack: from another port of this host, each period, a measured_cp
  // of the arm's pose moved by `offset` (m) with a Timestamp 1000 s ahead,
  // to the streamer's destination. False with the reason (the socket).
  bool start_hijack(const Vec3& offset, std::string& error);
  void stop_hijack();
  devio::Endpoint hijack_local() const;
  // The next n periods each carry one more measured_cp, from the streamer's
  // own socket, 5 cm off the arm, with a Timestamp of 1e9 and 1e308 in
  // turn: what a corrupted or forged sample from the streamer looks like.
  void far_future_next(int n);
  // A flood: `rate` forged measured_cp per second from another port of this
  // host to `to`, in a burst every millisecond, on a thread of its own.
  bool start_flood(double rate, const devio::Endpoint& to, std::string& error);
  void stop_flood();

 private:
  void run();
  void step_locked(double tau_end);
  void receive_locked();
  void send_locked();
  void send_datagram_locked(const char* data, std::size_t n, bool lossy = true);
  void apply_locked(const devio::ClientMessage& m);
  void take_wrench(const double force[3]);
  void take_flag(bool absolute);
  bool command_state_locked(std::string_view name);
  void publish_state(const devio::OperatingStateMessage& s);
  // Queue the state for the listener when it changed since the last one.
  void note_state_locked();
  // Call the listener with what note_state_locked queued (mutex_ not held).
  void notify_state();

  MtmEmulatorOptions o_;
  devio::UdpLink link_;
  devio::Endpoint destination_;
  mutable std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  // Under mutex_.
  sim::MasterArm arm_;
  bool ci_zero_ = true;
  int64_t zero_since_ns_ = 1;  // zero since before the first servo_ci
  sim::Rng rng_;
  bool started_ = false;
  double tau_ = 0.0;        // s of the arm's (and the hand's) clock
  double t_now_ = 0.0;      // s since start
  bool grasped_ = false;    // grasp_on_command: the first servo_ci came
  double grasp_at_ = 0.0;   // s since start, when it did
  double t_origin_ = 0.0;   // steady clock at start
  devio::CartesianImpedance ci_ = devio::zero_impedance();
  MtmControl control_ = MtmControl::kImpedance;
  Vec3 wrench_ = Vec3::Zero();
  bool cf_absolute_ = false;  // the dVRK's default
  Vec3 f_applied_ = Vec3::Zero();
  double f_max_ = 0.0;
  devio::OperatingStateMessage state_;
  double homed_at_ = -1.0;  // tau at which homing completes, or < 0
  MtmEmulatorCounters counters_;
  double loss_ = 0.0;
  bool silent_ = false;
  int corrupt_ = 0, oversize_ = 0, nan_ = 0, inf_ = 0, out_of_range_ = 0, stale_ = 0, repeat_ = 0;
  double last_stamp_ = 0.0;  // the Timestamp of the last good measured_cp sent
  sim::Rng resend_rng_;
  std::string last_cp_;      // the last measured_cp datagram sent, for re-sends
  // The listeners (under listener_mutex_, taken before mutex_, never
  // inside it) and the states queued for the state listener (mutex_).
  std::mutex listener_mutex_;
  std::function<void(const devio::OperatingStateMessage&)> state_listener_;
  std::function<void(std::string_view, bool)> press_listener_;
  std::deque<devio::OperatingStateMessage> state_queue_;
  devio::OperatingStateMessage queued_state_;
  devio::UdpLink hijack_;    // the second sender, while it runs
  bool hijacking_ = false;
  Vec3 hijack_offset_ = Vec3::Zero();
  int far_future_ = 0;
  // The flood's thread, socket and count (its own, no mutex).
  std::thread flood_thread_;
  std::atomic<bool> flooding_{false};
  std::atomic<uint64_t> flood_sent_{0};
  // Last: its callbacks take mutex_, so it goes first.
  std::unique_ptr<MtmRosSubscriber> ros_;
  std::atomic<bool> ros_open_{false};
};

}  // namespace vfix::emulate
