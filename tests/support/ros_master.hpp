// A ROS 1 master of the test's own: `rosmaster --core -p <free port>` as a
// child process on loopback (ROS_MASTER_URI=http://127.0.0.1:PORT,
// ROS_IP=127.0.0.1, logs in a temporary directory), one per test process
// (ros::init binds a process to one master), killed when the tests end.
// Waits are bounded; nothing here asserts timing.
#pragma once

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

namespace vfix::mtmtest {

inline uint16_t free_tcp_port() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t n = sizeof a;
  uint16_t port = 0;
  if (s >= 0 && bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      getsockname(s, reinterpret_cast<sockaddr*>(&a), &n) == 0)
    port = ntohs(a.sin_port);
  if (s >= 0) close(s);
  return port;
}

inline bool tcp_answers(uint16_t port) {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  if (s < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  const bool ok = connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(s);
  return ok;
}

class RosMaster {
 public:
  static RosMaster& get() {
    static RosMaster m;
    return m;
  }
  ~RosMaster() {
    stop();
    remove_logs();
  }
  void remove_logs() {
    std::error_code ec;
    if (!log_dir_.empty()) std::filesystem::remove_all(log_dir_, ec);
  }

  static std::string executable() {
    const char* path = std::getenv("PATH");
    std::string p = path != nullptr ? path : "/usr/bin:/bin";
    p += ":/usr/bin";
    std::size_t at = 0;
    while (at <= p.size()) {
      const std::size_t colon = p.find(':', at);
      const std::string dir = p.substr(at, colon == std::string::npos ? std::string::npos : colon - at);
      const std::string exe = (dir.empty() ? "." : dir) + "/rosmaster";
      if (access(exe.c_str(), X_OK) == 0) return exe;
      if (colon == std::string::npos) break;
      at = colon + 1;
    }
    return "";
  }

  // Start (once; again after stop) and wait until it listens.
  bool start(std::string& why) {
    if (pid_ > 0) return true;
    const std::string exe = executable();
    if (exe.empty()) {
      why = "rosmaster is not installed (python3-rosmaster)";
      return false;
    }
    if (port_ == 0) {
      port_ = free_tcp_port();
      char dir[] = "/tmp/vfix-rosmaster-XXXXXX";
      if (mkdtemp(dir) != nullptr) log_dir_ = dir;
      // Before any ros::init in this process: it reads them once.
      setenv("ROS_MASTER_URI", uri().c_str(), 1);
      setenv("ROS_IP", "127.0.0.1", 1);
      unsetenv("ROS_HOSTNAME");
      if (!log_dir_.empty()) {
        setenv("ROS_HOME", log_dir_.c_str(), 1);
        setenv("ROS_LOG_DIR", log_dir_.c_str(), 1);
      }
    }
    const std::string port = std::to_string(port_);
    const std::string log = log_dir_.empty() ? "/dev/null" : log_dir_ + "/rosmaster.out";
    pid_ = fork();
    if (pid_ == 0) {
      FILE* out = std::freopen(log.c_str(), "a", stdout);
      if (out != nullptr) dup2(fileno(stdout), 2);
      execl(exe.c_str(), "rosmaster", "--core", "-p", port.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    if (pid_ < 0) {
      why = std::string("fork: ") + std::strerror(errno);
      pid_ = -1;
      return false;
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!tcp_answers(port_)) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        why = "rosmaster exited at start (see " + log + ")";
        return false;
      }
      if (std::chrono::steady_clock::now() > until) {
        stop();
        why = "rosmaster did not listen on " + port + " within 30 s";
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return true;
  }

  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) != pid_) {
      if (std::chrono::steady_clock::now() > until) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    // The port is free again when nothing answers on it.
    const auto gone = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (tcp_answers(port_) && std::chrono::steady_clock::now() < gone)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  // SIGKILL, reaped: the master's sockets close at once (a test that
  // times what follows the master's loss).
  void kill_now() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }

  bool running() const { return pid_ > 0; }
  std::string uri() const { return "http://127.0.0.1:" + std::to_string(port_); }

 private:
  RosMaster() = default;
  pid_t pid_ = -1;
  uint16_t port_ = 0;
  std::string log_dir_;
};

// Kills the master when the tests end (before roscpp's own exit handlers).
class RosMasterEnvironment : public ::testing::Environment {
 public:
  void TearDown() override {
    RosMaster::get().stop();
    RosMaster::get().remove_logs();
  }
};

}  // namespace vfix::mtmtest

// [test body] The master, or a skip when rosmaster is not installed.
#define VFIX_NEED_ROS_MASTER()                                                     \
  do {                                                                             \
    if (vfix::mtmtest::RosMaster::executable().empty())                            \
      GTEST_SKIP() << "rosmaster is not installed (python3-rosmaster): ROS tests skipped"; \
    std::string why_;                                                              \
    ASSERT_TRUE(vfix::mtmtest::RosMaster::get().start(why_)) << why_;              \
  } while (0)
