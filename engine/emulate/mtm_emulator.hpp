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
// state_command (enable, disable, home, unhome, pause, resume) drives
// operating_state.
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
#include <memory>
#include <mutex>
#include <string>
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
  bool start_homed = false;   // a freshly powered arm must be homed
  // The hand grasps the handle at the first command taken (servo_ci or a
  // ROS wrench), and its trajectory starts then (until then the arm rests
  // where the trajectory begins): as sim_master's operator starts at the
  // session's first
  // sample, so that a script's `simulate` stand-in and this emulator move
  // in step. false: the hand moves from start().
  bool grasp_on_command = false;
  double homing_time = 0.05;  // s busy before is_homed
  // Button events with a "Type" field; false: what a stock prmEventButton
  // gives (no JSON of its own: the mtsGenericObject fields only).
  bool button_type = true;

  static sim::MasterArmParams default_arm_params() noexcept;
};

struct MtmEmulatorCounters {
  uint64_t periods = 0;
  uint64_t servo_ci = 0;       // impedances taken
  uint64_t servo_cf = 0;       // wrenches taken from ROS (body/servo_cf)
  uint64_t cf_flags = 0;       // body/set_cf_orientation_absolute messages
  uint64_t state_commands = 0;
  uint64_t ros_state_commands = 0;          // taken from /<arm>/state_command
  uint64_t ros_state_commands_refused = 0;  // not valid in the arm's state
  uint64_t ros_operating_states = 0;        // operating_state messages published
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
  // Subscribe to the arm's ROS topics (link 2). False with the reason.
  bool open_ros(const MtmRosOptions& options, std::string& error);
  void close_ros();
  // Publishers connected to /<arm>/body/servo_cf (0 without open_ros).
  unsigned ros_publishers() const { return ros_ ? ros_->publishers() : 0u; }
  // Subscribers to the pedal's Joy topics (0 without open_ros).
  unsigned ros_button_subscribers(const std::string& pedal) const {
    return ros_ ? ros_->button_subscribers(pedal) : 0u;
  }
  // [any] A CRTK state command as the arm takes it from the dVRK's ROS
  // bridge: applied only where prmOperatingState::ValidCommand allows it
  // (DISABLED: enable, disable, unhome; ENABLED: enable, disable, pause,
  // unhome, home; PAUSED: disable, pause, resume, unhome; FAULT: enable,
  // disable, unhome); homing keeps the arm busy for homing_time. False
  // (counted) when refused.
  bool command_state(const std::string& name);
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
  // Hand-initiated state changes (a power loss, an e-stop).
  void set_operating_state(devio::OperatingState s, bool homed);

  // Faults. loss: the fraction of datagrams dropped, each way. silent: send
  // nothing (still reads). The next n measured_cp go out corrupted (cut
  // JSON), oversized (1500 bytes), or with a null (jsoncpp's NaN) in place
  // of a coordinate, or 50 m away.
  void set_loss(double fraction);
  void set_silent(bool silent);
  void corrupt_next(int n);
  void oversize_next(int n);
  void nan_next(int n);
  void out_of_range_next(int n);
  // The next n measured_cp carry an older Timestamp (stale: reordered on the
  // way) or the last one sent again (repeated), 10 cm off where the arm is.
  void stale_next(int n);
  void repeat_next(int n);
  // A console event (Clutch, Coag, ...) forwarded as a write-event.
  void press(const std::string& event_name, bool pressed);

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
  int corrupt_ = 0, oversize_ = 0, nan_ = 0, out_of_range_ = 0, stale_ = 0, repeat_ = 0;
  double last_stamp_ = 0.0;  // the Timestamp of the last good measured_cp sent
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
  devio::OperatingStateMessage ros_state_sent_{};  // the emulator's thread
  bool ros_state_ever_ = false;
};

}  // namespace vfix::emulate
