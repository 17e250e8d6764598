#include "emulate/mtm_emulator_ros.hpp"

#if VFIX_HAVE_ROSCPP
#include "devio/ros1_init.hpp"

#include <ros/callback_queue.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <geometry_msgs/WrenchStamped.h>
#include <std_msgs/Bool.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#endif

namespace vfix::emulate {

#if VFIX_HAVE_ROSCPP

struct MtmRosSubscriber::Impl {
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Subscriber wrench, flag;
  std::thread thread;
  std::atomic<bool> running{false};
  WrenchFn on_wrench;
  FlagFn on_flag;
};

bool MtmRosSubscriber::available() noexcept { return true; }
MtmRosSubscriber::MtmRosSubscriber() : impl_(std::make_unique<Impl>()) {}
MtmRosSubscriber::~MtmRosSubscriber() { close(); }

bool MtmRosSubscriber::open(const MtmRosOptions& o, WrenchFn on_wrench, FlagFn on_flag,
                            std::string& error) {
  if (impl_->running.load()) return true;
  if (!devio::ros1_ensure_init(o.master_uri, "", "vfix_emulate_mtm", o.connect_timeout,
                               "start roscore, or set ROS_MASTER_URI", master_uri_, error))
    return false;
  impl_->on_wrench = std::move(on_wrench);
  impl_->on_flag = std::move(on_flag);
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
  } catch (const std::exception& e) {
    error = std::string("cannot subscribe on ROS: ") + e.what();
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
  impl_->wrench.shutdown();
  impl_->flag.shutdown();
  impl_->nh.reset();
}

unsigned MtmRosSubscriber::publishers() const {
  return impl_->running.load() ? static_cast<unsigned>(impl_->wrench.getNumPublishers()) : 0u;
}

#else

struct MtmRosSubscriber::Impl {};
bool MtmRosSubscriber::available() noexcept { return false; }
MtmRosSubscriber::MtmRosSubscriber() = default;
MtmRosSubscriber::~MtmRosSubscriber() = default;
bool MtmRosSubscriber::open(const MtmRosOptions&, WrenchFn, FlagFn, std::string& error) {
  error = "vfix was built without roscpp (install libroscpp-dev, libgeometry-msgs-dev, libstd-msgs-dev)";
  return false;
}
void MtmRosSubscriber::close() {}
unsigned MtmRosSubscriber::publishers() const { return 0; }

#endif

}  // namespace vfix::emulate
