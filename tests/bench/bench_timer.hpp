// A per-query timer for latency distributions: the TSC (invariant on this
// machine's CPUs: constant_tsc, nonstop_tsc), calibrated once against
// steady_clock. Reading it costs ~10 ns where clock_gettime through
// kvm-clock costs more, and its cost is measured and reported, not hidden.
#pragma once

#include <cstdint>
#include <vector>

namespace vfix::bench {

// Ticks now, ordered after the preceding loads (lfence) so a query's work
// is not reordered across the read.
uint64_t ticks() noexcept;
// Seconds per tick (calibrated on first use over ~50 ms).
double seconds_per_tick();
// Median cost of one ticks()-to-ticks() pair, in seconds.
double timer_overhead_seconds();

struct Percentiles {
  double median = 0, p90 = 0, p99 = 0, max = 0, mean = 0;  // seconds
};
// Sorts `samples` (ticks) in place.
Percentiles percentiles(std::vector<uint64_t>& samples);

}  // namespace vfix::bench
