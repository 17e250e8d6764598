// The guardian's figure (docs/devices.md, "The guardian"): over N sessions
// per signal, `vfix run` commanding an emulated MTM is killed (SIGKILL),
// crashed (SIGSEGV) or stopped (SIGSTOP), and the delay from its last
// heartbeat (the guardian's report) to the zero servo_ci taken by the arm
// (the emulator's clock: the same CLOCK_MONOTONIC) is measured. Prints the
// median, p99 and largest per signal, and how many sessions got no zero.
//
//   vfix_guardian_bench [--kills N] [--vfix PATH]   (default 100, the built vfix)
#include "integration/emulator_process.hpp"
#include "support/guarded_session.hpp"


#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {


double quantile(std::vector<double> v, double q) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  int kills = 100;
  std::string vfix = VFIX_BINARY;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--kills") == 0 && i + 1 < argc) kills = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--vfix") == 0 && i + 1 < argc) vfix = argv[++i];
    else {
      std::fprintf(stderr, "usage: vfix_guardian_bench [--kills N] [--vfix PATH]\n");
      return 2;
    }
  }
  if (kills < 1) kills = 1;
  std::printf("signal,sessions,no_zero,median_ms,p99_ms,max_ms\n");
  int failures = 0;
  for (const int sig : {SIGKILL, SIGSEGV, SIGSTOP}) {
    std::vector<double> delays;
    int missing = 0;
    for (int k = 0; k < kills; ++k) {
      vfix::test::GuardedSession s(vfix, vfix::test::free_udp_port());
      if (!s.started() || !s.wait_commanded(20.0)) {
        std::fprintf(stderr, "session %d did not start:\n%s\n", k, s.output().c_str());
        ++missing;
        continue;
      }
      const vfix::test::GuardedOutcome r = s.hit(sig);
      if (!r.zeroed || r.delay_ms < 0) {
        ++missing;
        std::fprintf(stderr, "%s, session %d: no zero measured\n%s\n", sigabbrev_np(sig), k,
                     r.output.c_str());
        continue;
      }
      delays.push_back(r.delay_ms);
    }
    failures += missing;
    std::printf("SIG%s,%d,%d,%.3f,%.3f,%.3f\n", sigabbrev_np(sig), kills, missing,
                quantile(delays, 0.5), quantile(delays, 0.99),
                delays.empty() ? -1.0 : *std::max_element(delays.begin(), delays.end()));
    std::fflush(stdout);
  }
  return failures == 0 ? 0 : 1;
}
