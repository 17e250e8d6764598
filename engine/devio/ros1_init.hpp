// ROS 1's once-per-process initialisation, shared by the dvrk_mtm plugin's
// link 2 and `vfix emulate mtm --ros` (which may share one process in
// tests): the first caller names the node and the master; a later caller
// that names another master is refused. No SIGINT handler (the engine owns
// signals), no rosout. Compiled as C++17 (ROS 1's headers are not C++20) in
// vfix_ros1_init, only when roscpp is found. [main]
#pragma once

#include <string>

namespace vfix::devio {

// master_uri "": ROS_MASTER_URI, else http://localhost:11311. node_name "":
// `default_name`, anonymous. Then waits up to connect_timeout_s for the
// master to answer (and bounds roscpp's own retries by it). True with the
// master's URI in `uri`; false with the reason in `error`, which ends with
// `hint` (what the user should do) when no master answers.
bool ros1_ensure_init(const std::string& master_uri, const std::string& node_name,
                      const char* default_name, double connect_timeout_s, const char* hint,
                      std::string& uri, std::string& error);

}  // namespace vfix::devio
