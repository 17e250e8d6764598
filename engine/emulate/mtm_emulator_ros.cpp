#include "emulate/mtm_emulator_ros.hpp"

#if VFIX_HAVE_ROSCPP
#include "devio/ros1_crtk_msgs.hpp"
#include "devio/ros1_init.hpp"

#include <ros/callback_queue.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/Bool.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <map>
#include <thread>
#include <vector>
#endif

namespace vfix::emulate {

#if VFIX_HAVE_ROSCPP

struct MtmRosSubscriber::Impl {
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> nh, root;
  ros::Subscriber wrench, flag, state_command;
  ros::Publisher operating_state;
  // pedal -> its topics' publishers (the console's event and the raw input)
  std::map<std::string, std::vector<ros::Publisher>> buttons;
  // The publishers and the map of them, against close() and each other.
  std::mutex publish_mutex;
  std::thread thread;
  std::atomic<bool> running{false};
  WrenchFn on_wrench;
  FlagFn on_flag;
  StateCommandFn on_state_command;
};

bool MtmRosSubscriber::available() noexcept { return true; }
MtmRosSubscriber::MtmRosSubscriber() : impl_(std::make_unique<Impl>()) {}
MtmRosSubscriber::~MtmRosSubscriber() { close(); }

bool MtmRosSubscriber::open(const MtmRosOptions& o, WrenchFn on_wrench, FlagFn on_flag,
                            StateCommandFn on_state_command, std::string& error) {
  if (impl_->running.load()) return true;
  if (!devio::ros1_ensure_init(o.master_uri, "", "vfix_emulate_mtm", o.connect_timeout,
                               "start roscore, or set ROS_MASTER_URI", master_uri_, error))
    return false;
  impl_->on_wrench = std::move(on_wrench);
  impl_->on_flag = std::move(on_flag);
  impl_->on_state_command = std::move(on_state_command);
  try {
    impl_->nh = std::make_unique<ros::NodeHandle>("/" + o.arm);
    impl_->nh->setCallbackQueue(&impl_->queue);
    Impl* m = impl_.get();
    // As the dVRK's bridge takes them: every message, in order. No
    // tcpNoDelay asked: the plugin must not depend on the subscriber for it.
    impl_->wrench = impl_->nh->subscribe<geometry_msgs::WrenchStamped>(
        "body/servo_cf", 100,
        [m](const geometry_msgs::WrenchStamped::ConstPtr& w) {
          const double f[3] = {w->wrench.force.x, w->wrench.force.y, w->wrench.force.z};
          const double t[3] = {w->wrench.torque.x, w->wrench.torque.y, w->wrench.torque.z};
          if (m->on_wrench) m->on_wrench(f, t);
        });
    impl_->flag = impl_->nh->subscribe<std_msgs::Bool>(
        "body/set_cf_orientation_absolute", 10,
        [m](const std_msgs::Bool::ConstPtr& b) {
          if (m->on_flag) m->on_flag(b->data);
        });
    impl_->state_command = impl_->nh->subscribe<devio::crtk::StringStamped>(
        "state_command", 10, [m](const devio::crtk::StringStamped::ConstPtr& c) {
          if (m->on_state_command) m->on_state_command(c->string);
        });
    impl_->operating_state = impl_->nh->advertise<devio::crtk::OperatingState>("operating_state", 10);
    impl_->root = std::make_unique<ros::NodeHandle>();
    impl_->root->setCallbackQueue(&impl_->queue);
    const std::string c = "/" + o.console + "/", f = "/" + o.footpedals + "/";
    const std::map<std::string, std::vector<std::string>> topics = {
        {"clutch", {c + "clutch", f + "clutch"}},
        {"camera", {c + "camera", f + "camera"}},
        {"operator", {c + "operator_present"}},
        {"coag", {f + "coag"}},
        {"bicoag", {f + "bicoag"}},
    };
    impl_->buttons.clear();
    for (const auto& [pedal, names] : topics)
      for (const std::string& t : names)
        impl_->buttons[pedal].push_back(impl_->root->advertise<sensor_msgs::Joy>(t, 10));
  } catch (const std::exception& e) {
    error = std::string("cannot subscribe or advertise on ROS: ") + e.what();
    impl_->buttons.clear();
    impl_->root.reset();
    impl_->nh.reset();
    return false;
  }
  topic_ = impl_->wrench.getTopic();
  impl_->running.store(true);
  impl_->thread = std::thread([m = impl_.get()] {
    while (m->running.load(std::memory_order_acquire)) m->queue.callAvailable(ros::WallDuration(0.01));
  });
  return true;
}

void MtmRosSubscriber::close() {
  if (!impl_->running.exchange(false)) return;
  if (impl_->thread.joinable()) impl_->thread.join();
  // Under the publishers' lock: a listener may be publishing right now.
  std::lock_guard<std::mutex> lock(impl_->publish_mutex);
  impl_->wrench.shutdown();
  impl_->flag.shutdown();
  impl_->state_command.shutdown();
  impl_->operating_state.shutdown();
  impl_->buttons.clear();
  impl_->root.reset();
  impl_->nh.reset();
}

unsigned MtmRosSubscriber::publishers() const {
  return impl_->running.load() ? static_cast<unsigned>(impl_->wrench.getNumPublishers()) : 0u;
}

unsigned MtmRosSubscriber::state_command_publishers() const {
  return impl_->running.load() ? static_cast<unsigned>(impl_->state_command.getNumPublishers()) : 0u;
}

unsigned MtmRosSubscriber::operating_state_subscribers() const {
  return impl_->running.load() ? static_cast<unsigned>(impl_->operating_state.getNumSubscribers()) : 0u;
}

void MtmRosSubscriber::publish_operating_state(const char* state, bool is_homed, bool is_busy) {
  std::lock_guard<std::mutex> lock(impl_->publish_mutex);
  if (!impl_->running.load()) return;
  devio::crtk::OperatingState m;
  m.header.stamp = ros::Time::now();
  m.state = state;
  m.is_homed = is_homed;
  m.is_busy = is_busy;
  impl_->operating_state.publish(m);
}

bool MtmRosSubscriber::publish_button(const std::string& pedal, int value) {
  std::lock_guard<std::mutex> lock(impl_->publish_mutex);
  if (!impl_->running.load()) return false;
  const auto it = impl_->buttons.find(pedal);
  if (it == impl_->buttons.end()) return false;
  sensor_msgs::Joy j;
  j.header.stamp = ros::Time::now();
  j.buttons.push_back(value);
  for (ros::Publisher& p : it->second) p.publish(j);
  return true;
}

unsigned MtmRosSubscriber::button_subscribers(const std::string& pedal) const {
  std::lock_guard<std::mutex> lock(impl_->publish_mutex);
  if (!impl_->running.load()) return 0;
  const auto it = impl_->buttons.find(pedal);
  unsigned n = 0;
  if (it != impl_->buttons.end())
    for (const ros::Publisher& p : it->second) n += p.getNumSubscribers();
  return n;
}

#else

struct MtmRosSubscriber::Impl {};
bool MtmRosSubscriber::available() noexcept { return false; }
MtmRosSubscriber::MtmRosSubscriber() = default;
MtmRosSubscriber::~MtmRosSubscriber() = default;
bool MtmRosSubscriber::open(const MtmRosOptions&, WrenchFn, FlagFn, StateCommandFn, std::string& error) {
  error = "vfix was built without ROS 1 (install libroscpp-dev, libgeometry-msgs-dev, libstd-msgs-dev, "
          "libsensor-msgs-dev)";
  return false;
}
void MtmRosSubscriber::close() {}
unsigned MtmRosSubscriber::publishers() const { return 0; }
unsigned MtmRosSubscriber::state_command_publishers() const { return 0; }
unsigned MtmRosSubscriber::operating_state_subscribers() const { return 0; }
void MtmRosSubscriber::publish_operating_state(const char*, bool, bool) {}
bool MtmRosSubscriber::publish_button(const std::string&, int) { return false; }
unsigned MtmRosSubscriber::button_subscribers(const std::string&) const { return 0; }

#endif

}  // namespace vfix::emulate
