// The MTM emulator's ROS 1 side (`vfix emulate mtm --ros`), with the
// topic names and types of the dVRK 2.2 generation (cisst-ros 2.2.0's
// mts_ros_crtk_bridge, dvrk-ros 2.2.1's dvrk_console, crtk_msgs 1.1.0):
// - what the bridge gives the arm from vfix's link 2: /<arm>/body/servo_cf
//   (geometry_msgs/WrenchStamped), /<arm>/body/set_cf_orientation_absolute
//   (std_msgs/Bool) and /<arm>/state_command (crtk_msgs/StringStamped);
// - what it publishes: /<arm>/operating_state (crtk_msgs/OperatingState)
//   on every change only, as the bridge does (an event, not a stream);
//   the console's buttons as sensor_msgs/Joy, buttons = [1] pressed, [0]
//   released, [2] clicked: /<console>/{clutch,camera,operator_present}
//   and /<footpedals>/{clutch,camera,coag,bicoag}.
// Callbacks run on this object's own spinner thread (a private callback
// queue), never on the emulator's periodic task; the publish calls are
// thread-safe.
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
  std::string console = "console";
  std::string footpedals = "footpedals";
};

class MtmRosSubscriber {
 public:
  // force, torque: N, N*m as the message carries them.
  using WrenchFn = std::function<void(const double force[3], const double torque[3])>;
  using FlagFn = std::function<void(bool absolute)>;
  using StateCommandFn = std::function<void(const std::string& command)>;

  MtmRosSubscriber();
  ~MtmRosSubscriber();
  MtmRosSubscriber(const MtmRosSubscriber&) = delete;
  MtmRosSubscriber& operator=(const MtmRosSubscriber&) = delete;

  static bool available() noexcept;  // built with roscpp
  // [main] ros::init once per process, wait for the master, subscribe.
  bool open(const MtmRosOptions& options, WrenchFn on_wrench, FlagFn on_flag,
            StateCommandFn on_state_command, std::string& error);
  void close();
  // Publishers connected to the wrench topic.
  unsigned publishers() const;
  // Publishers connected to state_command; subscribers to operating_state.
  unsigned state_command_publishers() const;
  unsigned operating_state_subscribers() const;
  // [any] One /<arm>/operating_state message ("DISABLED", "ENABLED", ...).
  void publish_operating_state(const char* state, bool is_homed, bool is_busy);
  // [any] One Joy message on each of the pedal's topics ("clutch",
  // "coag", "camera", "bicoag", "operator"); value 1 pressed, 0 released,
  // 2 clicked. False for a pedal the console has no topic for.
  bool publish_button(const std::string& pedal, int value);
  // Subscribers to the pedal's topics now (summed).
  unsigned button_subscribers(const std::string& pedal) const;
  const std::string& topic() const noexcept { return topic_; }
  const std::string& master_uri() const noexcept { return master_uri_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string topic_, master_uri_;
};

}  // namespace vfix::emulate
