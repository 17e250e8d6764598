// The MTM emulator's ROS 1 side (`vfix emulate mtm --ros`): what the
// dVRK's ROS bridge (cisst-ros mts_ros_crtk_bridge) gives the arm from
// vfix's link 2, /<arm>/body/servo_cf (geometry_msgs/WrenchStamped) and
// /<arm>/body/set_cf_orientation_absolute (std_msgs/Bool). Callbacks run on
// this object's own spinner thread (a private callback queue), never on
// the emulator's periodic task.
//
// C++17 and free of ROS headers: ROS 1's generated messages do not build
// as C++20, so mtm_emulator_ros.cpp is compiled as C++17 on its own.
#pragma once

#include <functional>
#include <memory>
#include <string>

namespace vfix::emulate {

struct MtmRosOptions {
  std::string arm = "MTMR";
  std::string master_uri;        // "": ROS_MASTER_URI, else http://localhost:11311
  double connect_timeout = 2.0;  // s
};

class MtmRosSubscriber {
 public:
  // force, torque: N, N*m as the message carries them.
  using WrenchFn = std::function<void(const double force[3], const double torque[3])>;
  using FlagFn = std::function<void(bool absolute)>;

  MtmRosSubscriber();
  ~MtmRosSubscriber();
  MtmRosSubscriber(const MtmRosSubscriber&) = delete;
  MtmRosSubscriber& operator=(const MtmRosSubscriber&) = delete;

  static bool available() noexcept;  // built with roscpp
  // [main] ros::init once per process, wait for the master, subscribe.
  bool open(const MtmRosOptions& options, WrenchFn on_wrench, FlagFn on_flag, std::string& error);
  void close();
  // Publishers connected to the wrench topic.
  unsigned publishers() const;
  const std::string& topic() const noexcept { return topic_; }
  const std::string& master_uri() const noexcept { return master_uri_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_, master_uri_;
};

}  // namespace vfix::emulate
