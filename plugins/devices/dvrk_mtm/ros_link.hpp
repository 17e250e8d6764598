// Link 2 of the dvrk_mtm plugin: the force stream as ROS 1
// geometry_msgs/WrenchStamped on /<arm>/body/servo_cf, for labs that run
// the dVRK's ROS bridge (see docs/devices.md, "Link 2").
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
// sender thread (and the main thread in open/close). The haptic thread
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
};

struct RosLinkCounters {
  std::atomic<uint64_t> sent{0};      // wrenches published to a subscriber
  // Not published: replaced by a newer one before the sender took it, or
  // published while no subscriber was connected.
  std::atomic<uint64_t> dropped{0};
  std::atomic<uint64_t> zeros{0};     // zero wrenches published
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

  std::unique_ptr<Impl> impl_;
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
