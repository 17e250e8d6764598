// Link 2 of the dvrk_mtm plugin, ROS 1 through the dVRK's own bridge
// (cisst-ros, dvrk_robot; see docs/devices.md, "Link 2"), for what a stock
// sawSocketStreamer cannot carry:
// - the force stream as geometry_msgs/WrenchStamped on /<arm>/body/servo_cf
//   (force_link "ros");
// - enabling and homing: crtk_msgs/StringStamped on /<arm>/state_command,
//   and the result on /<arm>/operating_state (enable_link "ros"): cisst has
//   no JSON reader for a std::string, so over the streamer the arm gets '';
// - the console's pedals and buttons, sensor_msgs/Joy on /<console>/clutch,
//   /<console>/camera, /<console>/operator_present, /<footpedals>/coag and
//   /<footpedals>/bicoag (pedal_link "ros"): cisst's prmEventButton has no
//   JSON, so the streamer sends {"Button":null} for a press and a release.
// And the link's health: the ROS master must keep answering (see lost()).
//
// Why body/servo_cf and not spatial/servo_cf: the dVRK applies
// spatial/servo_cf through cisst's spatial Jacobian, which is taken about
// the origin of the arm's kinematic chain and in its axes, without the
// arm's base frame (the one measured_cp includes): a pure force at the
// handle would need a moment p x f in a frame vfix does not see.
// body/servo_cf with body/set_cf_orientation_absolute true applies the
// force at the handle, in the axes of measured_cp's reference frame: the
// device's W exactly. The link publishes that flag latched, again before
// the first wrench after a pause and every second while it streams.
//
// Threads. roscpp allocates and locks, so it runs only on the link's own
// threads (the sender, and a receiver for the subscriptions and the health
// check) and on the main thread (open, close, send_state_command). The haptic thread
// hands it the latest wrench through a wait-free single-slot mailbox (a
// seqlock; the latest value wins) and wakes it with sem_post; any thread
// may ask for a zero (a ticket newer than every wrench before it).
//
// C++17 on purpose: ROS 1's generated messages use std::allocator<void>::
// rebind, which C++20 removed, so ros_link.cpp builds as C++17 and this
// header keeps to it (no Eigen, no span).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

namespace vfix::dvrk {

struct RosLinkOptions {
  std::string arm = "MTMR";      // the topics' namespace
  std::string master_uri;        // "": ROS_MASTER_URI, else http://localhost:11311
  std::string node_name;         // "": vfix_dvrk_mtm, anonymous
  double connect_timeout = 2.0;  // s, for the master to answer
  bool force = true;             // the wrench stream (force_link "ros")
  bool state = false;            // state_command and operating_state (enable_link "ros")
  bool pedals = false;           // the console's Joy topics (pedal_link "ros")
  // The namespaces of the console's button topics (dvrk-ros 2.2: "console";
  // sawIntuitiveResearchKit 2.4 names them after the console) and of the
  // foot pedals' raw inputs.
  std::string console = "console";
  std::string footpedals = "footpedals";
  // s between two asks of the master whether it is there.
  double health_interval = 0.01;
};

// What /<arm>/operating_state said last. Codes as devio::OperatingState
// (0 UNDEFINED, 1 DISABLED, 2 ENABLED, 3 PAUSED, 4 FAULT).
struct RosOperatingState {
  bool have = false;
  uint8_t state = 0;
  bool is_homed = false;
  bool is_busy = false;
};

struct RosLinkCounters {
  std::atomic<uint64_t> sent{0};      // wrenches published to a subscriber
  // Not published: replaced by a newer one before the sender took it, or
  // published while no subscriber was connected.
  std::atomic<uint64_t> dropped{0};
  std::atomic<uint64_t> zeros{0};     // zero wrenches published
  std::atomic<uint64_t> state_commands{0};  // state_command messages published
  std::atomic<uint64_t> operating_states{0};  // operating_state messages received
  std::atomic<uint64_t> button_events{0};   // Joy messages taken
  std::atomic<uint64_t> button_malformed{0};  // Joy messages without buttons[0] in 0..2
};

class RosLink {
 public:
  RosLink();
  ~RosLink();
  RosLink(const RosLink&) = delete;
  RosLink& operator=(const RosLink&) = delete;

  // Whether this build has roscpp.
  static bool available() noexcept;

  // [main] ros::init once per process, wait for the master, advertise,
  // start the sender. False with the reason (the master's URI named).
  bool open(const RosLinkOptions& options, std::string& error);
  // [main] Publish what is pending, stop the sender, unadvertise.
  void close();
  bool is_open() const noexcept { return open_.load(std::memory_order_acquire); }
  const std::string& topic() const noexcept { return topic_; }
  const std::string& master_uri() const noexcept { return master_uri_; }

  // [haptic: the one writer of the slot] The force to apply, N, W axes.
  // Wait-free, no allocation.
  void post(const double f_W[3]) noexcept;
  // [haptic] Take back a wrench not yet published (link 1 carries the
  // force now, and a late wrench would switch the arm back to it).
  void withdraw() noexcept;
  // [any thread] A zero wrench, newer than everything posted before.
  void post_zero() noexcept;
  // [main] post_zero, then wait (bounded) until the sender published it.
  bool zero_and_wait(double timeout) noexcept;

  // [main] Publish `name` ("enable", "home", "resume", ...) on
  // /<arm>/state_command. Not latched: a console that connects later must
  // not get a stale "enable"; a message published before the connection is
  // up is lost, so the caller repeats it while it waits. False when the
  // state part is not open.
  bool send_state_command(const char* name);
  // [any] Subscribers connected to state_command (the arm's bridge).
  uint32_t state_command_subscribers() const;
  // [any] Wait-free: the last operating_state message.
  RosOperatingState operating_state() const noexcept;
  // [haptic] Wait-free: the VFIX_BUTTON_* bits held now, and those pressed
  // (or clicked) since the last call even if released since, so that a tap
  // between two ticks is seen once.
  uint32_t take_buttons() noexcept;
  // [any] Wait-free. The master stopped answering (checked every
  // health_interval on the receiver thread): latched until close. ROS 1's
  // topic connections outlive the master, but a lab whose master is gone
  // has lost the console's pedals and its dead-man (operator_present)
  // with no way back short of a restart, so the plugin treats it as the
  // link's loss and zeroes the arm.
  bool lost() const noexcept { return lost_.load(std::memory_order_acquire); }
  // [haptic-safe: built at open] "link 2 (ROS 1) lost: the master at URI
  // does not answer".
  const char* lost_message() const noexcept { return lost_message_.c_str(); }
  // Topics, for messages [main].
  std::string state_topic() const { return "/" + arm_ + "/state_command"; }
  std::string pedal_topics() const;

  const RosLinkCounters& counters() const noexcept { return counters_; }
  // Subscribers connected to the wrench topic now (the sender's view).
  uint32_t subscribers() const noexcept { return subscribers_.load(std::memory_order_relaxed); }

 private:
  struct Impl;
  struct Slot {
    uint64_t ticket = 0;
    bool wrench = false;  // false: withdrawn
    double f[3] = {0, 0, 0};
  };
  bool read_slot(Slot& out) const noexcept;
  void write_slot(bool wrench, const double* f) noexcept;
  void wake() noexcept;
  void run();
  void receive();

  std::unique_ptr<Impl> impl_;
  std::string arm_, console_, footpedals_, lost_message_;
  bool force_ = true;
  std::atomic<bool> lost_{false};
  // operating_state, packed: bit 7 have, bits 0-2 state, 3 homed, 4 busy.
  std::atomic<uint32_t> op_state_{0};
  std::atomic<uint32_t> buttons_level_{0}, buttons_latch_{0};
  std::atomic<bool> open_{false};
  std::string topic_, master_uri_;
  // The mailbox.
  std::atomic<uint64_t> tickets_{0};
  std::atomic<uint64_t> seq_{0};  // odd while the haptic thread writes
  std::atomic<uint64_t> slot_ticket_{0};
  std::atomic<bool> slot_wrench_{false};
  std::atomic<double> slot_f_[3];
  std::atomic<uint64_t> zero_ticket_{0};
  std::atomic<uint64_t> posted_{0};      // post + post_zero calls
  std::atomic<uint64_t> published_{0};   // the newest ticket the sender handled
  std::atomic<uint32_t> subscribers_{0};
  RosLinkCounters counters_;
};

}  // namespace vfix::dvrk
