#include "loop/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace vfix {
namespace {

std::string refused(const std::string& what, int err, const char* hint) {
  std::string s = what + ": refused: " + std::strerror(err);
  if (hint != nullptr && *hint != '\0') s += std::string(" (") + hint + ")";
  return s;
}

}  // namespace

long locked_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmLck:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
  return -1;
}

RealtimeApplied apply_realtime(const RealtimeOptions& o) {
  RealtimeApplied out;
  if (o.cpu >= 0) {
    const std::string what = "CPU affinity " + std::to_string(o.cpu);
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(o.cpu, &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    out.notes.push_back(err == 0 ? what + ": applied"
                                 : refused(what, err, "no such CPU, or not allowed by the cpuset"));
  }
  if (o.lock_memory) {
    const std::string what = "mlockall(MCL_CURRENT|MCL_FUTURE)";
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      // Success is not proof: the sanitizers' runtimes intercept mlockall
      // and return 0 without locking anything. The kernel's count says.
      const long kib = locked_kib();
      if (kib == 0) {
        out.notes.push_back(what + ": refused: it returned success but locked nothing (VmLck 0 kB; "
                                   "a sanitizer build ignores mlockall)");
      } else {
        out.memory_locked = true;
        out.notes.push_back(what + ": applied for the run" +
                            (kib > 0 ? " (" + std::to_string(kib) + " kB locked)" : std::string()));
      }
    } else {
      const int err = errno;
      out.notes.push_back(refused(what, err, "raise RLIMIT_MEMLOCK or grant CAP_IPC_LOCK"));
    }
  }
  if (o.fifo) {
    const std::string what = "SCHED_FIFO priority " + std::to_string(o.fifo_priority);
    sched_param param{};
    param.sched_priority = o.fifo_priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    out.notes.push_back(err == 0 ? what + ": applied"
                                 : refused(what, err, "needs CAP_SYS_NICE or an rtprio limit"));
  }
  if (out.notes.empty())
    out.notes.push_back("no real-time options requested: SCHED_OTHER, memory not locked, any CPU");
  // Always: a SCHED_OTHER thread's timed sleeps may end up to its timer slack
  // (50 us by default) late, which the pre-deadline spin would have to
  // cover. SCHED_FIFO threads have no slack; for them this changes nothing.
  if (prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) == 0)
    out.notes.push_back("timer slack 1 ns: applied");
  else
    out.notes.push_back(refused("timer slack 1 ns", errno, ""));
  return out;
}

}  // namespace vfix
