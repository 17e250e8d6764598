// A `vfix run` child commanding an in-process emulated MTM (dvrk_mtm, a
// wall the resting hand is 5 mm into), for the guardian's tests and its
// benchmark: start it, wait until the arm holds a non-zero impedance, hit
// the child with a signal, and measure when the zero servo_ci reaches the
// arm against the last heartbeat the guardian reports
// (docs/devices.md, "The guardian").
#pragma once

#include "emulate/mtm_emulator.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace vfix::test {

struct GuardedOutcome {
  bool commanded = false;  // the arm held a non-zero impedance before the signal
  bool zeroed = false;     // a zero servo_ci reached it after
  bool reported = false;   // the guardian's line, with its heartbeat, was read
  double delay_ms = -1;    // zero taken by the arm - last heartbeat
  std::string output;      // vfix's and the guardian's stdout and stderr
};

class GuardedSession {
 public:
  // `extra`: more `vfix run` arguments; `seconds`: the run's length.
  GuardedSession(const std::string& vfix, int port, const std::string& extra = "",
                 double seconds = 120) {
    emulate::MtmEmulatorOptions o;
    o.destination = devio::Endpoint{0x7f000001u, static_cast<uint16_t>(port)};
    o.start_homed = true;
    emu_ = std::make_unique<emulate::MtmEmulator>(o);
    std::string error;
    if (!emu_->open(error)) {
      error_ = "emulator: " + error;
      return;
    }
    emu_->start();
    std::vector<std::string> words{vfix,      "run",         "--master",
                                   "dvrk_mtm", "--slave",    "none",
                                   "--fixture", "wall",       "--set",
                                   "dvrk_mtm.port=" + std::to_string(port),
                                   "--set",     "wall.point=0,0,5mm",
                                   "--seconds", std::to_string(seconds)};
    for (std::size_t a = 0, b; a < extra.size(); a = b + 1) {
      b = extra.find(' ', a);
      if (b == std::string::npos) b = extra.size();
      if (b > a) words.push_back(extra.substr(a, b - a));
    }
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
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    out_fd_ = fds[0];
    // The guardian inherits the pipe too, so it ends only when both have.
    reader_ = std::thread([this] {
      char buf[4096];
      for (ssize_t n; (n = ::read(out_fd_, buf, sizeof buf)) > 0;) {
        std::lock_guard<std::mutex> lock(mutex_);
        out_.append(buf, static_cast<std::size_t>(n));
      }
      reader_done_.store(true, std::memory_order_release);
    });
  }

  ~GuardedSession() {
    if (pid_ > 0) {
      ::kill(pid_, SIGCONT);
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    // The guardian lets go 200 ms after a death; the pipe then closes.
    if (reader_.joinable()) reader_.join();
    if (out_fd_ >= 0) ::close(out_fd_);
    if (emu_) emu_->stop();
  }

  bool started() const { return pid_ > 0 && error_.empty(); }
  const std::string& error() const { return error_; }
  pid_t pid() const { return pid_; }
  emulate::MtmEmulator& emulator() { return *emu_; }

  std::string output() {
    std::lock_guard<std::mutex> lock(mutex_);
    return out_;
  }

  // Until the arm holds a non-zero impedance (the wall's element).
  bool wait_commanded(double seconds) {
    return poll_until(seconds, [&] { return emu_->zero_since_ns() == 0; });
  }

  // Signal the child, then measure. After SIGSTOP the child is left stopped.
  GuardedOutcome hit(int signal, double wait_s = 5.0) {
    GuardedOutcome r;
    r.commanded = emu_->zero_since_ns() == 0;
    ::kill(pid_, signal);
    r.zeroed = poll_until(wait_s, [&] { return emu_->zero_since_ns() != 0; });
    const int64_t zero_ns = emu_->zero_since_ns();
    static const std::regex line("zero sent to dvrk_mtm[^\\n]*heartbeat_ns (-?[0-9]+), sent_ns");
    std::smatch m;
    poll_until(2.0, [&] {
      const std::string out = output();
      return std::regex_search(out, m, line);
    });
    r.output = output();
    if (std::regex_search(r.output, m, line)) {
      r.reported = true;
      const int64_t beat = std::stoll(m[1]);
      if (r.zeroed && beat > 0) r.delay_ms = static_cast<double>(zero_ns - beat) * 1e-6;
    }
    return r;
  }

  // Reap a killed child.
  // The exit status, once what vfix wrote has been read (the pipe's end:
  // the guardian it spawned holds it too, and leaves once vfix has gone;
  // bounded, so that a lingering one cannot hang the test).
  int wait_exit() {
    int status = 0;
    if (pid_ <= 0 || ::waitpid(pid_, &status, 0) != pid_) return -1;
    pid_ = -1;
    poll_until(5.0, [&] { return reader_done_.load(std::memory_order_acquire); });
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  template <class F>
  static bool poll_until(double seconds, F done) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!done()) {
      if (std::chrono::steady_clock::now() > until) return false;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return true;
  }

  std::unique_ptr<emulate::MtmEmulator> emu_;
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::thread reader_;
  std::atomic<bool> reader_done_{false};
  std::mutex mutex_;
  std::string out_, error_;
};

}  // namespace vfix::test
