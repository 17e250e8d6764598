#include "devio/ros1_init.hpp"

#include <ros/master.h>
#include <ros/ros.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

namespace vfix::devio {

namespace {

bool init_once(const std::string& master_uri, const std::string& node_name,
               const char* default_name, std::string& uri, std::string& error) {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  std::string want = master_uri;
  if (want.empty()) {
    const char* env = std::getenv("ROS_MASTER_URI");
    want = env != nullptr && *env != '\0' ? env : "http://localhost:11311";
  }
  if (!ros::isInitialized()) {
    ros::M_string remap;
    remap["__master"] = want;
    uint32_t options = ros::init_options::NoSigintHandler | ros::init_options::NoRosout;
    std::string name = node_name;
    if (name.empty()) {
      name = default_name;
      options |= ros::init_options::AnonymousName;
    }
    try {
      ros::init(remap, name, options);
    } catch (const std::exception& e) {
      error = std::string("ros::init failed: ") + e.what();
      return false;
    }
  } else if (!master_uri.empty() && ros::master::getURI() != master_uri) {
    error = "ROS is already initialised in this process with the master " + ros::master::getURI() +
            ", not " + master_uri + " (one master per process)";
    return false;
  }
  uri = ros::master::getURI();
  return true;
}

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

bool ros1_ensure_init(const std::string& master_uri, const std::string& node_name,
                      const char* default_name, double connect_timeout_s, const char* hint,
                      std::string& uri, std::string& error) {
  if (!init_once(master_uri, node_name, default_name, uri, error)) return false;
  // Never wait for ever on a master that went away (advertise, shutdown).
  ros::master::setRetryTimeout(ros::WallDuration(connect_timeout_s));
  const double until = wall_s() + connect_timeout_s;
  while (!ros::master::check()) {
    if (wall_s() > until) {
      char secs[32];
      std::snprintf(secs, sizeof secs, "%g", connect_timeout_s);
      error = "no ROS master answers at " + uri + " within " + secs + " s: " + hint;
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace vfix::devio
