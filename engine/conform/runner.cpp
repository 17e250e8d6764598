#include "conform/runner.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace vfix::conform {
namespace {

using Clock = std::chrono::steady_clock;

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

[[noreturn]] void child_main(int fd, const std::function<CheckResult()>& fn) {
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  CheckResult r;
  try {
    r = fn();
  } catch (const std::exception& e) {
    r = CheckResult::fail(std::string("the check ended with an exception: ") + e.what());
  } catch (...) {
    r = CheckResult::fail("the check ended with an unknown exception");
  }
  write_all(fd, serialize(r));
  ::close(fd);
  std::fflush(nullptr);
  ::_exit(0);  // no atexit handlers or static destructors of the parent's state
}

std::string signal_text(int sig) {
  const char* name = sigabbrev_np(sig);
  return "signal " + std::to_string(sig) + (name != nullptr ? std::string(" (SIG") + name + ")" : "");
}

}  // namespace

CheckResult run_in_child(const std::function<CheckResult()>& fn, double timeout_s) {
  const auto start = Clock::now();
  int fds[2];
  if (::pipe(fds) != 0) return CheckResult::fail(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);  // nothing buffered may be written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return CheckResult::fail(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], fn);
  }
  ::close(fds[1]);

  std::string text;
  bool timed_out = false;
  const auto deadline = start + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) break;
    if (ready == 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child is done (or dead)
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  CheckResult r;
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", timeout_s);
  if (timed_out) {
    r = CheckResult::fail(std::string("timed out after ") + limit + " s (killed)");
  } else if (WIFSIGNALED(status)) {
    r = CheckResult::fail("crashed: " + signal_text(WTERMSIG(status)));
  } else if (!deserialize(text, r)) {
    r = CheckResult::fail("crashed: exited with code " +
                          std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                          " without a result (see stderr for a sanitizer report)");
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

}  // namespace vfix::conform
