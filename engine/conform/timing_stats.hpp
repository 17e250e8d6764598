// What the timing checks share: the verdict on a set of measured call
// times (p50, p99, max against --budget-us; over budget WARNs, and FAILs
// only under --strict) with the machine's noise (the spread of a fixed
// reference workload timed the same way) alongside.
#pragma once

#include <vector>

#include "conform/check.hpp"

namespace vfix::conform {

inline constexpr int kTimingWarmup = 1000;
inline constexpr int kTimingCalls = 20000;

// `us`: one entry per measured call, in microseconds (reordered). The
// budget is --budget-us unless given.
CheckResult timing_verdict(const Context& c, std::vector<double>& us, double budget_us = 0);

}  // namespace vfix::conform
