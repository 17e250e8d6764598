#include "ros_probe.hpp"

#include <ros/connection_manager.h>
#include <ros/ros.h>

#include <dirent.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <cstdlib>

namespace vfix::mtmtest {

NodelayCount tcpros_publisher_sockets() {
  NodelayCount c;
  if (!ros::isStarted()) return c;
  const uint32_t port = ros::ConnectionManager::instance()->getTCPPort();
  DIR* d = opendir("/proc/self/fd");
  if (d == nullptr) return c;
  while (dirent* e = readdir(d)) {
    char* end = nullptr;
    const long fd = std::strtol(e->d_name, &end, 10);
    if (end == e->d_name || *end != '\0') continue;
    sockaddr_in local{}, peer{};
    socklen_t n = sizeof local, m = sizeof peer;
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&local), &n) != 0) continue;
    if (local.sin_family != AF_INET || ntohs(local.sin_port) != port) continue;
    if (getpeername(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&peer), &m) != 0) continue;
    int v = 0;
    socklen_t vl = sizeof v;
    if (getsockopt(static_cast<int>(fd), IPPROTO_TCP, TCP_NODELAY, &v, &vl) != 0) continue;
    (v != 0 ? c.with : c.without) += 1;
  }
  closedir(d);
  return c;
}

}  // namespace vfix::mtmtest
