#include "conform/timing_stats.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include "conform/probe.hpp"

namespace vfix::conform {
namespace {

constexpr int kReferenceRuns = 2000;

using Clock = std::chrono::steady_clock;

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

// A fixed ~1 us of arithmetic, timed like an evaluate.
double reference_spread() {
  std::vector<double> us;
  us.reserve(kReferenceRuns);
  volatile double sink = 0;
  for (int r = 0; r < kReferenceRuns; ++r) {
    const auto t0 = Clock::now();
    double x = 1.0;
    for (int i = 0; i < 400; ++i) x = x * 1.0000001 + 1e-9;
    sink = x;
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  (void)sink;
  const double p50 = quantile(us, 0.5);
  const double p99 = quantile(us, 0.99);
  return p50 > 0 ? p99 / p50 : 0;
}

}  // namespace

CheckResult timing_verdict(const Context& c, std::vector<double>& us, double budget_us) {
  if (us.empty()) return CheckResult::skip("no calls timed");
  const double budget = budget_us > 0 ? budget_us : c.options.budget_us;
  const double p50 = quantile(us, 0.5);
  const double p99 = quantile(us, 0.99);
  const double worst = *std::max_element(us.begin(), us.end());
  const double noise = reference_spread();
  const std::string figures = "p50 " + num(p50) + " us, p99 " + num(p99) + " us, max " + num(worst) +
                              " us over " + std::to_string(us.size()) + " calls (budget " +
                              num(budget) + " us; reference workload p99/p50 " +
                              num(noise) + ")";
  CheckResult r;
  if (p99 <= budget)
    r = CheckResult::pass(figures);
  else if (c.options.strict())
    r = CheckResult::fail("p99 over budget: " + figures);
  else
    r = CheckResult::warn("p99 over budget (FAILs under --strict): " + figures);
  return r.metric("p50_us", p50).metric("p99_us", p99).metric("max_us", worst).metric("noise_ratio", noise);
}

}  // namespace vfix::conform
