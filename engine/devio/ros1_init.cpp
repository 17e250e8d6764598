#include "devio/ros1_init.hpp"

#include <ros/master.h>
#include <ros/ros.h>

#include <cstdint>
#include <cstdlib>
#include <exception>
#include <mutex>

namespace vfix::devio {

bool ros1_ensure_init(const std::string& master_uri, const std::string& node_name,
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

}  // namespace vfix::devio
