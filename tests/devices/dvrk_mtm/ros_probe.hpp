// What the tests ask roscpp directly, from a C++17 file of its own
// (ros_probe.cpp: ROS 1's messages do not build as C++20).
#pragma once

namespace vfix::mtmtest {

struct NodelayCount {
  int with = 0, without = 0;
};
// This process's accepted TCPROS connections (the publisher's ends), by
// whether TCP_NODELAY is set on them.
NodelayCount tcpros_publisher_sockets();

}  // namespace vfix::mtmtest
