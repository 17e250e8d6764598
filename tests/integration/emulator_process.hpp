// `vfix emulate mtm|slave` as a child process for a test: started with its
// arguments, its first line read (where it listens), its output kept, and
// stopped (SIGTERM, then SIGKILL) at scope end. Loopback only.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace vfix::test {

// A UDP port on 127.0.0.1 that was free a moment ago (bound, read, closed).
inline int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = -1;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  if (fd >= 0) ::close(fd);
  return port;
}

class EmulatorProcess {
 public:
  enum class Priority { normal, realtime };
  // `args` after `vfix emulate`, split at spaces (no quoting). `realtime`:
  // the child runs SCHED_FIFO (priority 70, below vfix run's haptic thread
  // at 80) when this process may grant it (root, CAP_SYS_NICE), so that a
  // loaded machine's other work cannot make an emulated device go silent
  // past its 30 ms watchdog; else normal, and realtime() says so. The
  // emulators sleep between periods, so FIFO takes little CPU.
  explicit EmulatorProcess(const std::string& args, Priority priority = Priority::normal) {
    std::vector<std::string> words{VFIX_BINARY, "emulate"};
    std::istringstream in(args);
    for (std::string w; in >> w;) words.push_back(w);
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    int fds[2];
    if (::pipe(fds) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    int rc = -1;
    if (priority == Priority::realtime) {
      posix_spawnattr_t attr;
      posix_spawnattr_init(&attr);
      sched_param sp{};
      sp.sched_priority = 70;
      posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSCHEDULER);
      posix_spawnattr_setschedpolicy(&attr, SCHED_FIFO);
      posix_spawnattr_setschedparam(&attr, &sp);
      rc = posix_spawn(&pid_, argv[0], &fa, &attr, argv.data(), environ);
      posix_spawnattr_destroy(&attr);
      realtime_ = rc == 0;
    }
    if (rc != 0) rc = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    if (rc != 0) {
      pid_ = -1;
      ::close(fds[0]);
      return;
    }
    fd_ = fds[0];
    reader_ = std::thread([this] {
      char buf[512];
      ssize_t n;
      while ((n = ::read(fd_, buf, sizeof buf)) > 0) {
        std::lock_guard<std::mutex> lock(m_);
        out_.append(buf, static_cast<std::size_t>(n));
      }
    });
    // Its first line says where it is; 10 s is generous on a loaded machine.
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(m_);
        if (const auto nl = out_.find('\n'); nl != std::string::npos) {
          first_line_ = out_.substr(0, nl);
          break;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  ~EmulatorProcess() { stop(); }
  EmulatorProcess(const EmulatorProcess&) = delete;
  EmulatorProcess& operator=(const EmulatorProcess&) = delete;

  bool started() const { return pid_ > 0 && !first_line_.empty(); }
  // Whether the child got SCHED_FIFO (Priority::realtime, when permitted).
  bool realtime() const { return realtime_; }
  const std::string& first_line() const { return first_line_; }
  // The port of the first "127.0.0.1:PORT" in the first line, or -1.
  int port() const {
    const auto at = first_line_.find("127.0.0.1:");
    return at == std::string::npos ? -1 : std::atoi(first_line_.c_str() + at + 10);
  }
  std::string output() {
    std::lock_guard<std::mutex> lock(m_);
    return out_;
  }
  // SIGTERM, up to 3 s, then SIGKILL; the exit status (-1 if killed).
  int stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGTERM);
    int st = 0;
    bool gone = false;
    for (int i = 0; i < 300 && !gone; ++i) {
      gone = ::waitpid(pid_, &st, WNOHANG) == pid_;
      if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!gone) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &st, 0);
    }
    pid_ = -1;
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return status_;
  }

 private:
  pid_t pid_ = -1;
  bool realtime_ = false;
  int fd_ = -1;
  int status_ = -1;
  std::thread reader_;
  std::mutex m_;
  std::string out_;
  std::string first_line_;
};

}  // namespace vfix::test
