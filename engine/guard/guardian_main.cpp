// vfix-guardian: the process that outlives the engine (docs/devices.md,
// "The guardian"). No plugins, no scene, no allocation once running.
//
//   vfix-guardian --fd N          one session on an inherited socket (what
//                                 vfix run starts); exits when it ends
//   vfix-guardian --listen PATH   a lab's service: sessions from any vfix
//                                 that connects to PATH (vfix run --guardian PATH)
//   --poll-us U                   pass interval (default 500 us)
//
// It runs SCHED_FIFO above the haptic thread (priority 90) and locks its
// memory when it may; it says so either way. SIGTERM or SIGINT to a
// service: every armed slot gets its zero, then it exits.
#include "guard/guardian.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sched.h>
#include <string>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }

int usage(const char* why) {
  std::fprintf(stderr,
               "vfix-guardian: %s\n"
               "usage: vfix-guardian --fd N | --listen PATH [--poll-us U]\n",
               why);
  return 2;
}

bool parse_int(const char* s, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

void realtime(bool quiet) {
  sched_param sp{};
  sp.sched_priority = 90;
  const bool fifo = ::sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
  const bool locked = ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!quiet || !fifo)
    std::fprintf(stderr, "vfix-guardian: %s, %s\n",
                 fifo ? "SCHED_FIFO 90" : "normal scheduling (no CAP_SYS_NICE: delays may grow under load)",
                 locked ? "memory locked" : "memory not locked");
}

}  // namespace

int main(int argc, char** argv) {
  long fd = -1, poll_us = 500;
  const char* listen_path = nullptr;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--fd" && i + 1 < argc) {
      if (!parse_int(argv[++i], 0, 1 << 20, fd)) return usage("--fd: expected a descriptor number");
    } else if (a == "--listen" && i + 1 < argc) {
      listen_path = argv[++i];
    } else if (a == "--poll-us" && i + 1 < argc) {
      if (!parse_int(argv[++i], 50, 100'000, poll_us))
        return usage("--poll-us: expected 50 to 100000");
    } else {
      return usage(("unknown argument '" + a + "'").c_str());
    }
  }
  if ((fd >= 0) == (listen_path != nullptr)) return usage("give exactly one of --fd and --listen");

  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGHUP, SIG_IGN);
  vfix::guard::GuardianOptions o;
  o.poll_ns = poll_us * 1000;
  vfix::guard::Guardian g(o);

  if (fd >= 0) {
    // Spawned by one engine: a Ctrl-C is that engine's to handle.
    std::signal(SIGINT, SIG_IGN);
    std::signal(SIGTERM, on_stop);
    struct stat st {};
    if (::fstat(static_cast<int>(fd), &st) != 0 || !S_ISSOCK(st.st_mode))
      return usage("--fd: not a socket");
    realtime(true);
    g.add_session(static_cast<int>(fd));
    while (g.sessions() > 0 && g_stop == 0) g.step();
    if (g_stop != 0) g.fire_all("the guardian was told to stop");
    return 0;
  }

  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  const int s = ::socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (std::strlen(listen_path) + 1 > sizeof a.sun_path) return usage("--listen: path too long");
  std::strcpy(a.sun_path, listen_path);
  struct stat st {};
  // A socket left by an earlier run is replaced; anything else is not ours.
  if (::lstat(listen_path, &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      std::fprintf(stderr, "vfix-guardian: %s exists and is not a socket\n", listen_path);
      return 1;
    }
    ::unlink(listen_path);
  }
  if (s < 0 || ::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(s, 8) != 0) {
    std::fprintf(stderr, "vfix-guardian: cannot listen on %s: %s\n", listen_path,
                 std::strerror(errno));
    return 1;
  }
  realtime(false);
  std::fprintf(stderr, "vfix-guardian: listening on %s\n", listen_path);
  while (g_stop == 0) g.step(s);
  g.fire_all("the guardian service was stopped");
  ::unlink(listen_path);
  return 0;
}
