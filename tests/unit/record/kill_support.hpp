// A child process that records ~1 kHz samples stamped with the monotonic
// clock until the parent kill -9s it, once it has pushed a given number of
// samples and its bag holds at least one flush. Shared by the kill test (what
// is recovered) and the timing suite (how old the newest recovered sample
// is).
#pragma once

#include <sys/mman.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <new>
#include <optional>
#include <string>
#include <thread>

#include "core/clock.hpp"
#include "record/bag_reader.hpp"
#include "record/recorder.hpp"
#include "record_support.hpp"

namespace vfix::record::test {

struct KillShared {
  std::atomic<int64_t> last_push_ns;
  std::atomic<uint64_t> pushed;
};

// The child: pushes sample i at about i ms, publishing each push. A real
// pace (the recorder's flushes are timed), not a synchronisation: nothing
// waits on it.
[[noreturn]] inline void record_until_killed(const std::filesystem::path& p, KillShared* shared) {
  std::string error;
  auto rec = Recorder::start(p, {}, &error);
  if (!rec) ::_exit(3);
  int64_t next = monotonic_ns();
  for (uint64_t i = 0;; ++i) {
    const int64_t now = monotonic_ns();
    if (!rec->push(sample_at(i, static_cast<double>(now) * 1e-9))) ::_exit(4);
    shared->last_push_ns.store(now, std::memory_order_release);
    shared->pushed.store(i + 1, std::memory_order_release);
    next += 1'000'000;
    std::this_thread::sleep_for(std::chrono::nanoseconds(next - monotonic_ns()));
  }
}

struct KillResult {
  bool killed = false;       // the child was alive and died of SIGKILL
  std::string why;           // when not
  int64_t kill_ns = 0;       // monotonic
  int64_t last_push_ns = 0;  // the child's newest push before the kill
  uint64_t pushed = 0;
  std::optional<ExplorationBag> bag;  // what a reader recovers
  BagReadError read_error;
  double age() const {  // s, kill time - newest recovered sample
    return bag && !bag->samples.empty()
               ? static_cast<double>(kill_ns) * 1e-9 - bag->samples.back().t
               : 0.0;
  }
  double producer_gap() const { return static_cast<double>(kill_ns - last_push_ns) * 1e-9; }
};

// Forks the recording child, waits (up to `timeout_s` each) until it has
// pushed `pushed_before_kill` samples and its bag holds a flush, then kills
// it and reads the bag.
inline KillResult kill_after(const std::filesystem::path& p, uint64_t pushed_before_kill,
                             double timeout_s = 60.0) {
  KillResult r;
  void* mem = ::mmap(nullptr, sizeof(KillShared), PROT_READ | PROT_WRITE,
                     MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mem == MAP_FAILED) {
    r.why = "mmap failed";
    return r;
  }
  auto* shared = new (mem) KillShared{};
  const pid_t pid = ::fork();
  if (pid < 0) {
    r.why = "fork failed";
    ::munmap(mem, sizeof(KillShared));
    return r;
  }
  if (pid == 0) record_until_killed(p, shared);
  const auto deadline = [timeout_s] {
    return std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  };
  const auto until_pushed = deadline();
  while (shared->pushed.load(std::memory_order_acquire) < pushed_before_kill &&
         std::chrono::steady_clock::now() < until_pushed)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  // A flush on disk: otherwise "nothing recovered" would be the scheduler's
  // doing, not the recorder's.
  const auto until_flushed = deadline();
  for (;;) {
    BagReadError e;
    const auto b = read_bag(p, &e);
    if ((b && !b->samples.empty()) || std::chrono::steady_clock::now() >= until_flushed) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  r.last_push_ns = shared->last_push_ns.load(std::memory_order_acquire);
  r.pushed = shared->pushed.load(std::memory_order_acquire);
  r.kill_ns = monotonic_ns();
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::munmap(mem, sizeof(KillShared));
  r.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
  if (!r.killed)
    r.why = "the child ended by itself, status " + std::to_string(status) +
            " (3: start failed, 4: ring full)";
  else if (r.pushed < pushed_before_kill)
    r.why = "the child pushed only " + std::to_string(r.pushed) + " of " +
            std::to_string(pushed_before_kill) + " samples in " + std::to_string(timeout_s) + " s";
  r.bag = read_bag(p, &r.read_error);
  return r;
}

}  // namespace vfix::record::test
