#include "bench_timer.hpp"

#include <x86intrin.h>

#include <algorithm>
#include <chrono>
#include <numeric>

namespace vfix::bench {

uint64_t ticks() noexcept {
  _mm_lfence();
  const uint64_t t = __rdtsc();
  _mm_lfence();
  return t;
}

double seconds_per_tick() {
  static const double s = [] {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const uint64_t k0 = ticks();
    while (clock::now() - t0 < std::chrono::milliseconds(50)) {
    }
    const auto t1 = clock::now();
    const uint64_t k1 = ticks();
    return std::chrono::duration<double>(t1 - t0).count() / static_cast<double>(k1 - k0);
  }();
  return s;
}

double timer_overhead_seconds() {
  std::vector<uint64_t> d(10001);
  for (auto& x : d) {
    const uint64_t a = ticks();
    x = ticks() - a;
  }
  std::nth_element(d.begin(), d.begin() + 5000, d.end());
  return static_cast<double>(d[5000]) * seconds_per_tick();
}

Percentiles percentiles(std::vector<uint64_t>& s) {
  Percentiles p;
  if (s.empty()) return p;
  std::sort(s.begin(), s.end());
  const double k = seconds_per_tick();
  auto at = [&](double q) { return static_cast<double>(s[std::min(s.size() - 1, static_cast<size_t>(q * static_cast<double>(s.size())))]) * k; };
  p.median = at(0.5);
  p.p90 = at(0.9);
  p.p99 = at(0.99);
  p.max = static_cast<double>(s.back()) * k;
  p.mean = static_cast<double>(std::accumulate(s.begin(), s.end(), uint64_t{0})) / static_cast<double>(s.size()) * k;
  return p;
}

}  // namespace vfix::bench
