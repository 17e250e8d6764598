#include "loop/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/json_writer.hpp"

namespace vfix {

const char* to_string(StopReason r) noexcept {
  switch (r) {
    case StopReason::tick_limit: return "tick-limit";
    case StopReason::duration: return "duration";
    case StopReason::requested: return "requested";
    case StopReason::invariant: return "invariant";
  }
  return "unknown";
}

namespace {

template <class... Args>
std::string fmt(const char* format, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

std::string stats_row(const char* name, const LatencyStats& s) {
  if (s.count == 0) return fmt("  %-12s %10s\n", name, "-");
  return fmt("  %-12s %10.2f %10.2f %10.2f %10.2f %10.2f %10.2f\n", name, s.mean_s * 1e6,
             s.min_s * 1e6, s.p50_s * 1e6, s.p99_s * 1e6, s.p999_s * 1e6, s.max_s * 1e6);
}

// Regroups the fine buckets into at most `rows` rows of equal ratio between
// the smallest and largest recorded values, so the shape fits a terminal.
std::string ascii_histogram(const std::vector<HistogramBucket>& fine, int rows, int width) {
  if (fine.empty()) return "  (no ticks)\n";
  const double lo = fine.front().lower_s;
  const double hi = fine.back().upper_s;
  const double lo_pos = std::max(lo, 1e-9);
  const double ratio = hi / lo_pos;
  const int n = ratio < 1.0001 ? 1 : rows;
  std::vector<uint64_t> counts(static_cast<std::size_t>(n), 0);
  std::vector<double> edges(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) edges[static_cast<std::size_t>(i)] = lo_pos * std::pow(ratio, double(i) / n);
  edges.front() = lo;
  edges.back() = hi;
  uint64_t total = 0;
  for (const HistogramBucket& b : fine) {
    const double mid = 0.5 * (b.lower_s + b.upper_s);
    int row = n == 1 ? 0 : static_cast<int>(std::log(std::max(mid, lo_pos) / lo_pos) / std::log(ratio) * n);
    row = std::clamp(row, 0, n - 1);
    counts[static_cast<std::size_t>(row)] += b.count;
    total += b.count;
  }
  const uint64_t peak = *std::max_element(counts.begin(), counts.end());
  std::string out;
  for (int i = 0; i < n; ++i) {
    const uint64_t c = counts[static_cast<std::size_t>(i)];
    const int bar = peak ? static_cast<int>(std::lround(double(c) * width / double(peak))) : 0;
    out += fmt("  %9.2f - %9.2f us |%-*s| %8llu %5.1f%%\n", edges[static_cast<std::size_t>(i)] * 1e6,
               edges[static_cast<std::size_t>(i) + 1] * 1e6, width,
               std::string(static_cast<std::size_t>(c && bar == 0 ? 1 : bar), '#').c_str(),
               static_cast<unsigned long long>(c), 100.0 * double(c) / double(total));
  }
  return out;
}

void write_stats(JsonWriter& j, const LatencyStats& s) {
  j.begin_object();
  j.field("count", s.count);
  j.field("min_s", s.min_s);
  j.field("mean_s", s.mean_s);
  j.field("p50_s", s.p50_s);
  j.field("p99_s", s.p99_s);
  j.field("p999_s", s.p999_s);
  j.field("max_s", s.max_s);
  j.end_object();
}

}  // namespace

std::string format_report_text(const LoopReport& r) {
  std::string out;
  if (r.free_run)
    out += fmt("haptic loop: free run, %llu ticks in %.3f s, achieved %.1f Hz\n",
               static_cast<unsigned long long>(r.ticks), r.elapsed_s, r.achieved_rate_hz);
  else
    out += fmt("haptic loop: %llu ticks in %.3f s, target %.1f Hz, achieved %.1f Hz\n",
               static_cast<unsigned long long>(r.ticks), r.elapsed_s, r.target_rate_hz,
               r.achieved_rate_hz);
  out += fmt("stopped by: %s\n", to_string(r.stop_reason));
  if (!r.invariant_failure.empty()) {
    out += r.invariant_failure + "\n";
    if (r.invariant_failures > 1)
      out += fmt("  (%llu failures in all; the first is shown)\n",
                 static_cast<unsigned long long>(r.invariant_failures));
    out += "  the devices were commanded to zero force (slaves hold) and the loop stopped\n";
  }
  if (!r.free_run)
    out += fmt("deadline misses: %llu (deadlines skipped by re-phasing: %llu)\n",
               static_cast<unsigned long long>(r.deadline_misses),
               static_cast<unsigned long long>(r.skipped_deadlines));
  out += fmt("\n  %-12s %10s %10s %10s %10s %10s %10s\n", "phase (us)", "mean", "min", "p50",
             "p99", "p99.9", "max");
  out += stats_row("read", r.read);
  out += stats_row("evaluate", r.evaluate);
  out += stats_row("write", r.write);
  out += stats_row("compute", r.compute);
  out += stats_row("jitter", r.jitter);
  out += "\ncompute time:\n";
  out += ascii_histogram(r.compute_histogram, 12, 40);
  out += "\nreal-time:\n";
  for (const std::string& note : r.realtime_notes) out += "  " + note + "\n";
  out += "\nhaptic thread after on_start (rt guard):\n";
  if (!r.rt_guard.available) {
    out += "  allocation counting unavailable (vfix_rtguard is not linked into this executable)\n";
  } else {
    out += fmt("  allocations %llu, frees %llu",
               static_cast<unsigned long long>(r.rt_guard.allocations),
               static_cast<unsigned long long>(r.rt_guard.frees));
    out += r.rt_guard.locks_counted
               ? fmt(", locks %llu", static_cast<unsigned long long>(r.rt_guard.locks))
               : std::string(", locks not counted in this build");
    out += r.rt_guard.throws_counted
               ? fmt(", throws %llu", static_cast<unsigned long long>(r.rt_guard.throws))
               : std::string(", throws not counted in this build");
    out += "\n";
  }
  return out;
}

void write_report_json(JsonWriter& j, const LoopReport& r) {
  j.begin_object();
  j.field("ticks", r.ticks);
  j.field("elapsed_s", r.elapsed_s);
  j.field("free_run", r.free_run);
  j.field("target_rate_hz", r.target_rate_hz);
  j.field("achieved_rate_hz", r.achieved_rate_hz);
  j.field("stop_reason", to_string(r.stop_reason));
  if (!r.invariant_failure.empty()) {
    j.field("invariant_failure", r.invariant_failure);
    j.field("invariant_failures", r.invariant_failures);
  }
  j.field("deadline_misses", r.deadline_misses);
  j.field("skipped_deadlines", r.skipped_deadlines);
  j.key("phases").begin_object();
  j.key("read");
  write_stats(j, r.read);
  j.key("evaluate");
  write_stats(j, r.evaluate);
  j.key("write");
  write_stats(j, r.write);
  j.key("compute");
  write_stats(j, r.compute);
  j.end_object();
  j.key("jitter");
  write_stats(j, r.jitter);
  j.key("compute_histogram").begin_array();
  for (const HistogramBucket& b : r.compute_histogram) {
    j.begin_object();
    j.field("lower_s", b.lower_s);
    j.field("upper_s", b.upper_s);
    j.field("count", b.count);
    j.end_object();
  }
  j.end_array();
  j.key("realtime_notes").begin_array();
  for (const std::string& note : r.realtime_notes) j.value(note);
  j.end_array();
  j.key("rt_guard").begin_object();
  j.field("available", r.rt_guard.available);
  j.field("locks_counted", r.rt_guard.locks_counted);
  j.field("throws_counted", r.rt_guard.throws_counted);
  j.field("allocations", r.rt_guard.allocations);
  j.field("frees", r.rt_guard.frees);
  j.field("locks", r.rt_guard.locks);
  j.field("throws", r.rt_guard.throws);
  j.end_object();
  j.end_object();
}

}  // namespace vfix
