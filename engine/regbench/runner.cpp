#include "regbench/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include <time.h>

#include "core/register_method.hpp"
#include "register/registration.hpp"

namespace vfix::regbench {

namespace {
namespace runner_detail {

reg::Points to_points(std::span<const Vec3> v) {
  reg::Points p(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return p;
}

std::vector<Vec3> to_vectors(const reg::Points& p) {
  std::vector<Vec3> v(static_cast<size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) v[static_cast<size_t>(i)] = p.row(i).transpose();
  return v;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(at);
  const double f = at - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

double process_cpu_seconds() noexcept {
  timespec ts{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return std::nan("");
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string fmt(const char* f, double a) {
  if (std::isnan(a)) return "-";  // no case to give the figure
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

}  // namespace runner_detail
}  // namespace

using namespace runner_detail;

namespace {
// Method's order after identity is core's.
RegisterMethod core_method(Method m) noexcept { return static_cast<RegisterMethod>(static_cast<int>(m) - 1); }
}  // namespace

const char* name(Method m) noexcept { return m == Method::identity ? "identity" : vfix::name(core_method(m)); }

std::optional<Method> parse_method(std::string_view s) noexcept {
  if (s == "identity") return Method::identity;
  const std::optional<RegisterMethod> m = parse_register_method(s);
  if (!m) return std::nullopt;
  return static_cast<Method>(static_cast<int>(*m) + 1);
}

CaseResult run_case(const Case& c, Method m, const BenchOptions& options) {
  CaseResult r;
  r.spec = c.spec;
  r.method = m;
  std::vector<Vec3> moved = c.model.vertices;
  const auto start = std::chrono::steady_clock::now();
  const double cpu0 = options.jobs > 1 ? std::nan("") : process_cpu_seconds();
  try {
    if (m == Method::identity) {
      // The a-priori model as it is.
    } else {
      reg::RegisterInput in;
      in.fixed = to_points(c.scan);
      in.moving = to_points(c.model.vertices);
      in.triangles = c.model.triangles;
      reg::RegisterOptions o;
      o.method = core_method(m);
      o.threads = registration_threads(options);
      o.start.max_seconds = options.start_seconds;
      const reg::RegisterOutcome out = reg::register_sets(in, o);
      r.start_status = reg::name(out.start.status);
      r.start_cost = out.start.cost;
      if (!out.ok) {
        r.error = out.error;
        r.trustworthy = false;
      } else {
        moved = to_vectors(out.moved);
        r.trustworthy = out.quality.trustworthy;
        r.placement_cost_ratio = out.quality.placement_cost_ratio;
        r.placement_nodata_max = out.quality.placement_nodata_max;
        r.placement_nodata_rms = out.quality.placement_nodata_rms;
        for (const reg::Finding& f : out.quality.findings)
          r.findings += (r.findings.empty() ? "" : " ") + (f.untrustworthy ? f.code : "~" + f.code);
      }
    }
  } catch (const std::exception& e) {
    r.error = e.what();
    moved = c.model.vertices;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_seconds = process_cpu_seconds() - cpu0;
  r.judgement = judge(c, moved, options.rule);
  if (!r.error.empty()) r.judgement.success = false;
  return r;
}

int registration_threads(const BenchOptions& options) noexcept {
  if (options.threads > 0) return options.threads;
  return options.jobs > 1 ? 1 : kTimingThreads;
}

bool timing_conditions(const BenchOptions& options) noexcept {
  return options.jobs == 1 && registration_threads(options) == kTimingThreads &&
         options.case_options.points == kTimingPoints;
}

std::vector<CaseResult> run_registration_bench(const BenchOptions& options,
                                               const std::function<void(const CaseResult&)>& on_result) {
  std::vector<CaseResult> out;
  const int first = options.only_case.value_or(0);
  const int n = options.only_case ? 1 : std::max(0, options.cases);
  const auto run_one = [&](int k) {
    std::vector<CaseResult> rs;
    const Case c = make_case(options.seed, first + k, options.case_options);
    for (Method m : options.methods) rs.push_back(run_case(c, m, options));
    return rs;
  };
  const int jobs = std::clamp(options.jobs, 1, std::max(1, n));
  if (jobs == 1) {
    // On the calling thread, each result reported as it comes.
    for (int k = 0; k < n; ++k) {
      const Case c = make_case(options.seed, first + k, options.case_options);
      for (Method m : options.methods) {
        out.push_back(run_case(c, m, options));
        if (on_result) on_result(out.back());
      }
    }
    return out;
  }

  // Workers take the next case index; the calling thread hands the
  // finished cases on in index order. A case is a pure function of (seed,
  // index) and each registration owns its data, so which worker runs it
  // does not change its figures. NLopt's generator, the one process-wide
  // state a registration touches (the rigid start reseeds it per call), is
  // thread-local in Debian's libnlopt 2.7.1 (nlopt_srand and
  // nlopt_init_genrand write the Mersenne twister's state through
  // __tls_get_addr), so concurrent starts do not share it.
  struct Shared {
    std::mutex mu;
    std::condition_variable cv;
    std::vector<std::vector<CaseResult>> slots;
    std::vector<char> done;
    std::exception_ptr failure;
    std::atomic<int> next{0};
  } sh;
  sh.slots.resize(static_cast<size_t>(n));
  sh.done.assign(static_cast<size_t>(n), 0);
  const auto work = [&] {
    for (;;) {
      const int k = sh.next.fetch_add(1);
      if (k >= n) return;
      std::vector<CaseResult> rs;
      std::exception_ptr ex;
      try {
        rs = run_one(k);
      } catch (...) {
        ex = std::current_exception();
      }
      {
        const std::lock_guard<std::mutex> lock(sh.mu);
        sh.slots[static_cast<size_t>(k)] = std::move(rs);
        sh.done[static_cast<size_t>(k)] = 1;
        if (ex && !sh.failure) sh.failure = ex;
      }
      sh.cv.notify_all();
      if (ex) {
        sh.next.store(n);  // hand out no more cases
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  // Joins on every way out, on_result throwing included (no more cases are
  // handed out; the ones under way finish).
  struct Joiner {
    std::vector<std::thread>& pool;
    std::atomic<int>& next;
    int n;
    ~Joiner() {
      next.store(n);
      for (std::thread& t : pool)
        if (t.joinable()) t.join();
    }
  } joiner{pool, sh.next, n};
  pool.reserve(static_cast<size_t>(jobs));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(work);
  for (int k = 0; k < n; ++k) {
    std::vector<CaseResult> rs;
    {
      std::unique_lock<std::mutex> lock(sh.mu);
      sh.cv.wait(lock, [&] { return sh.done[static_cast<size_t>(k)] != 0 || sh.failure != nullptr; });
      if (sh.failure) break;
      rs = std::move(sh.slots[static_cast<size_t>(k)]);
    }
    for (CaseResult& r : rs) {
      out.push_back(std::move(r));
      if (on_result) on_result(out.back());
    }
  }
  std::exception_ptr failure;
  {
    const std::lock_guard<std::mutex> lock(sh.mu);
    failure = sh.failure;
  }
  if (failure) {
    sh.next.store(n);
    for (std::thread& t : pool) t.join();
    std::rethrow_exception(failure);
  }
  return out;
}

MethodSummary summarise(std::span<const CaseResult> results, Method m) {
  MethodSummary s;
  s.method = m;
  std::vector<double> e_in, e_n, e_t, e0_in, ratio, t, cpu;
  s.excess_max = std::nan("");
  s.small_excess_max = std::nan("");
  for (const CaseResult& r : results) {
    if (r.method != m) continue;
    ++s.cases;
    s.successes += r.judgement.success;
    s.trusted += r.trustworthy;
    s.misled += r.trustworthy && !r.judgement.success;
    s.cautious += !r.trustworthy && r.judgement.success;
    s.errors += !r.error.empty();
    e_in.push_back(r.judgement.after.in.rms * 1e3);
    e_n.push_back(r.judgement.after.in.normal * 1e3);
    e_t.push_back(r.judgement.after.in.tangential * 1e3);
    e0_in.push_back(r.judgement.before.in.rms * 1e3);
    const double excess = (r.judgement.after.out.rms - r.judgement.before.out.rms) * 1e3;
    s.excess_max = std::isnan(s.excess_max) ? excess : std::max(s.excess_max, excess);
    if (r.judgement.before.out.rms >= kRatioFloor) {
      ratio.push_back(r.judgement.out_ratio);
    } else {
      ++s.small_cases;
      s.small_excess_max = std::isnan(s.small_excess_max) ? excess : std::max(s.small_excess_max, excess);
    }
    t.push_back(r.seconds);
    if (std::isfinite(r.cpu_seconds)) cpu.push_back(r.cpu_seconds);
  }
  s.success_rate = s.cases > 0 ? static_cast<double>(s.successes) / s.cases : std::nan("");
  s.e_in_median = quantile(e_in, 0.5);
  s.e_in_p90 = quantile(e_in, 0.9);
  s.e_in_normal_median = quantile(e_n, 0.5);
  s.e_in_tangential_median = quantile(e_t, 0.5);
  s.e0_in_median = quantile(e0_in, 0.5);
  s.ratio_cases = static_cast<int>(ratio.size());
  s.ratio_median = quantile(ratio, 0.5);
  s.ratio_max = quantile(ratio, 1.0);
  s.time_median = quantile(t, 0.5);
  s.time_p95 = quantile(t, 0.95);
  s.time_max = quantile(t, 1.0);
  s.cpu_median = quantile(cpu, 0.5);
  s.cpu_p95 = quantile(cpu, 0.95);
  return s;
}

const char* name(Verdict v) noexcept {
  switch (v) {
    case Verdict::met: return "met";
    case Verdict::not_met: return "NOT met";
    case Verdict::not_judged: break;
  }
  return "not judged";
}

bool GoalCheck::all_met() const noexcept {
  return success == Verdict::met && e_in == Verdict::met && outside == Verdict::met && time == Verdict::met;
}

GoalCheck check_goals(const MethodSummary& s, const BenchOptions& options, const Goals& goals) {
  GoalCheck g;
  if (s.cases == 0) return g;
  const auto verdict = [](bool ok) { return ok ? Verdict::met : Verdict::not_met; };
  g.success = verdict(s.success_rate >= goals.success_rate);
  g.e_in = verdict(s.e_in_median <= goals.e_in_median);
  // NaN (no case of that kind) compares false: nothing to fail.
  const bool ratio_bad = s.ratio_cases > 0 && !(s.ratio_max <= goals.outside_ratio);
  const bool small_bad = s.small_cases > 0 && !(s.small_excess_max <= options.rule.outside_tolerance * 1e3);
  g.outside = verdict(!ratio_bad && !small_bad);
  if (timing_conditions(options)) g.time = verdict(s.time_p95 <= goals.seconds);
  return g;
}

std::string format_report(std::span<const CaseResult> results, const BenchOptions& options) {
  const bool timed = timing_conditions(options);
  std::string s;
  s += "Registration on partial scans: " + std::to_string(results.size()) + " registrations, seed " +
       std::to_string(options.seed) + "; vertex error against the truth, in the region (+" +
       fmt("%.0f", options.case_options.region_margin * 1e3) + " mm) and outside it.\n";
  s += "success: e_in <= " + fmt("%.2f", options.rule.max_in * 1e3) + " mm and e_out <= e0_out + " +
       fmt("%.2f", options.rule.outside_tolerance * 1e3) + " mm.\n";
  s += "run: " + std::to_string(std::max(1, options.jobs)) + " case(s) at a time, " +
       std::to_string(registration_threads(options)) + " thread(s) per registration, " +
       (options.case_options.points > 0 ? std::to_string(options.case_options.points) + " scan points"
                                        : std::string("500-5000 scan points")) +
       (timed ? " (the run-time goal's conditions)" : "") + ".\n\n";
  s += "| method | cases | success | e_in median | e_in p90 | e_in normal | e_in tangential | e0_in median | "
       "e_out/e0_out median | e_out/e0_out max | e_out - e0_out max | time median | time p95 | time max | cpu median | "
       "cpu p95 | errors | trusted | misled | over-cautious |\n";
  s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<MethodSummary> sums;
  for (Method m : options.methods) {
    const MethodSummary x = summarise(results, m);
    if (x.cases == 0) continue;
    sums.push_back(x);
    s += std::string("| ") + name(m) + " | " + std::to_string(x.cases) + " | " +
         fmt("%.0f %%", 100.0 * x.success_rate) + " | " + fmt("%.2f mm", x.e_in_median) + " | " +
         fmt("%.2f mm", x.e_in_p90) + " | " + fmt("%.2f mm", x.e_in_normal_median) + " | " +
         fmt("%.2f mm", x.e_in_tangential_median) + " | " + fmt("%.2f mm", x.e0_in_median) + " | " +
         fmt("%.2f", x.ratio_median) + " | " + fmt("%.2f", x.ratio_max) + " | " + fmt("%.2f mm", x.excess_max) +
         " | " + fmt("%.2f s", x.time_median) + " | " + fmt("%.2f s", x.time_p95) + " | " +
         fmt("%.2f s", x.time_max) + " | " + fmt("%.2f s", x.cpu_median) + " | " + fmt("%.2f s", x.cpu_p95) +
         " | " + std::to_string(x.errors) + " | " + std::to_string(x.trusted) + " | " +
         std::to_string(x.misled) + " | " + std::to_string(x.cautious) + " |\n";
  }
  s += "\n(e_in normal, tangential: medians of each part; e_out/e0_out over the cases with e0_out >= " +
       fmt("%.1f", kRatioFloor * 1e3) + " mm; time: wall per registration; cpu: the process's CPU time over it, "
       "all its threads, measured only one case at a time; misled: trustworthy by its own report but not a success; "
       "over-cautious: untrustworthy but a success.)\n";
  s += "\nSuccess per family (cases):\n\n| family |";
  for (Method m : options.methods) s += std::string(" ") + name(m) + " |";
  s += "\n|---|";
  for (size_t k = 0; k < options.methods.size(); ++k) s += "---|";
  s += "\n";
  for (Family f : kFamilies) {
    std::string row = "| ";
    row += name(f);
    row += " |";
    bool any = false;
    for (Method m : options.methods) {
      int ok = 0, n = 0;
      for (const CaseResult& r : results) {
        if (r.method == m && r.spec.family == f) {
          ++n;
          ok += r.judgement.success;
        }
      }
      any |= n > 0;
      char cell[32];
      std::snprintf(cell, sizeof cell, " %d/%d |", ok, n);
      row += cell;
    }
    if (any) s += row + "\n";
  }

  // The goals, per method (as `vfix bench` prints its targets).
  const Goals goals;
  s += "\nThe issue's goals (success >= " + fmt("%.0f %%", goals.success_rate * 100) + ", median e_in <= " +
       fmt("%.1f mm", goals.e_in_median) + ", outside never more than " +
       fmt("%.0f %%", (goals.outside_ratio - 1) * 100) + " worse than a priori, p95 time <= " +
       fmt("%.0f s", goals.seconds) + " at " + std::to_string(kTimingPoints) + " points, " +
       std::to_string(kTimingThreads) + " threads, one case at a time):\n";
  for (const MethodSummary& x : sums) {
    const GoalCheck g = check_goals(x, options, goals);
    s += std::string("goals (") + name(x.method) + "): success " + fmt("%.0f %%", 100 * x.success_rate) + ": " +
         name(g.success) + "; median e_in " + fmt("%.2f mm", x.e_in_median) + ": " + name(g.e_in) + "; outside ";
    if (x.ratio_cases > 0) {
      s += "max e_out/e0_out " + fmt("%.2f", x.ratio_max) + " over " + std::to_string(x.ratio_cases) + " case(s)";
    }
    if (x.small_cases > 0) {
      s += std::string(x.ratio_cases > 0 ? ", " : "") + "max e_out - e0_out " + fmt("%.2f mm", x.small_excess_max) +
           " (tolerance " + fmt("%.2f mm", options.rule.outside_tolerance * 1e3) + ") over " +
           std::to_string(x.small_cases) + " case(s) with e0_out < " + fmt("%.1f mm", kRatioFloor * 1e3);
    }
    s += std::string(": ") + name(g.outside) + "; time p95 " + fmt("%.2f s", x.time_p95) + " (max " +
         fmt("%.2f s", x.time_max) + ", cpu p95 " + fmt("%.2f s", x.cpu_p95) + "): " + name(g.time) + (timed ? "" : " (run --timing)") +
         (g.all_met() ? "; ALL MET" : "") + "\n";
  }
  return s;
}

std::string format_csv(std::span<const CaseResult> results) {
  std::string s =
      "case,organ,family,inner,coverage,points,method,success,e_in_mm,e_in_normal_mm,e_in_tangential_mm,"
      "e_out_mm,e0_in_mm,e0_out_mm,seconds,cpu_seconds,trustworthy,start,findings,error,placement_cost_ratio,"
      "placement_nodata_max_mm,placement_nodata_rms_mm\n";
  for (const CaseResult& r : results) {
    char b[512];
    std::snprintf(b, sizeof b, "%d,%s,%s,%s,%.4f,%d,%s,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,", r.spec.index,
                  geometry::organ_info(r.spec.organ).name, name(r.spec.family), name(r.spec.inner), r.spec.coverage,
                  r.spec.points, name(r.method), r.judgement.success ? 1 : 0, r.judgement.after.in.rms * 1e3,
                  r.judgement.after.in.normal * 1e3, r.judgement.after.in.tangential * 1e3,
                  r.judgement.after.out.rms * 1e3, r.judgement.before.in.rms * 1e3, r.judgement.before.out.rms * 1e3,
                  r.seconds);
    s += b;
    if (std::isfinite(r.cpu_seconds)) s += fmt("%.4f", r.cpu_seconds);
    s += std::string(r.trustworthy ? ",1," : ",0,") + (r.start_status.empty() ? "-" : r.start_status) + "," +
         r.findings + ",";
    std::string e = r.error;
    std::replace(e.begin(), e.end(), ',', ';');
    std::replace(e.begin(), e.end(), '\n', ' ');
    s += e + fmt(",%.4f", r.placement_cost_ratio) + fmt(",%.4f", r.placement_nodata_max * 1e3) +
         fmt(",%.4f", r.placement_nodata_rms * 1e3) + "\n";
  }
  return s;
}

std::string format_json(std::span<const CaseResult> results, const BenchOptions& options) {
  auto quote = [](const std::string& in) {
    std::string o = "\"";
    for (char ch : in) {
      if (ch == '"' || ch == '\\') o += '\\';
      if (ch == '\n') {
        o += "\\n";
        continue;
      }
      o += ch;
    }
    return o + "\"";
  };
  // NaN (no case to give a figure) is not JSON: null.
  const auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return std::string(b);
  };
  std::string s = "{\n  \"seed\": " + std::to_string(options.seed) + ",\n  \"jobs\": " +
                  std::to_string(std::max(1, options.jobs)) + ",\n  \"threads\": " +
                  std::to_string(registration_threads(options)) + ",\n  \"timing_conditions\": " +
                  (timing_conditions(options) ? "true" : "false") + ",\n  \"summary\": [\n";
  std::vector<MethodSummary> sums;
  for (Method m : options.methods) {
    const MethodSummary x = summarise(results, m);
    if (x.cases > 0) sums.push_back(x);
  }
  for (size_t i = 0; i < sums.size(); ++i) {
    const MethodSummary& x = sums[i];
    const GoalCheck g = check_goals(x, options);
    s += std::string("    {\"method\": \"") + name(x.method) + "\", \"cases\": " + std::to_string(x.cases) +
         ", \"success_rate\": " + num(x.success_rate) + ", \"e_in_median_mm\": " + num(x.e_in_median) +
         ", \"e_in_p90_mm\": " + num(x.e_in_p90) + ", \"out_ratio_median\": " + num(x.ratio_median) +
         ", \"out_ratio_max\": " + num(x.ratio_max) + ", \"out_ratio_cases\": " + std::to_string(x.ratio_cases) +
         ", \"small_excess_max_mm\": " + num(x.small_excess_max) + ", \"small_cases\": " +
         std::to_string(x.small_cases) + ", \"time_median_s\": " + num(x.time_median) +
         ", \"time_p95_s\": " + num(x.time_p95) + ", \"time_max_s\": " + num(x.time_max) +
         ", \"cpu_median_s\": " + num(x.cpu_median) + ", \"cpu_p95_s\": " + num(x.cpu_p95) +
         ", \"errors\": " + std::to_string(x.errors) + ", \"trusted\": " + std::to_string(x.trusted) +
         ", \"misled\": " + std::to_string(x.misled) + ", \"over_cautious\": " + std::to_string(x.cautious) +
         ", \"goals\": {\"success\": \"" + name(g.success) + "\", \"e_in\": \"" + name(g.e_in) +
         "\", \"outside\": \"" + name(g.outside) + "\", \"time\": \"" + name(g.time) + "\"}" +
         (i + 1 < sums.size() ? "},\n" : "}\n");
  }
  s += "  ],\n  \"results\": [\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const CaseResult& r = results[i];
    char b[640];
    std::snprintf(b, sizeof b,
                  "    {\"case\": %d, \"organ\": \"%s\", \"family\": \"%s\", \"inner\": \"%s\", \"coverage\": %.6f, "
                  "\"points\": %d, \"method\": \"%s\", \"success\": %s, \"e_in_mm\": %.9g, \"e_in_normal_mm\": %.9g, "
                  "\"e_in_tangential_mm\": %.9g, \"e_out_mm\": %.9g, \"e0_in_mm\": %.9g, \"e0_out_mm\": %.9g, "
                  "\"seconds\": %.4f, \"error\": ",
                  r.spec.index, geometry::organ_info(r.spec.organ).name, name(r.spec.family), name(r.spec.inner),
                  r.spec.coverage, r.spec.points, name(r.method), r.judgement.success ? "true" : "false",
                  r.judgement.after.in.rms * 1e3, r.judgement.after.in.normal * 1e3,
                  r.judgement.after.in.tangential * 1e3, r.judgement.after.out.rms * 1e3,
                  r.judgement.before.in.rms * 1e3, r.judgement.before.out.rms * 1e3, r.seconds);
    s += b + quote(r.error) + ", \"cpu_seconds\": " + num(r.cpu_seconds) + ", \"trustworthy\": " + (r.trustworthy ? "true" : "false") +
         ", \"start\": " + quote(r.start_status) + fmt(", \"start_cost_mm2\": %.9g", r.start_cost * 1e6) +
         fmt(", \"placement_cost_ratio\": %.9g", r.placement_cost_ratio) +
         fmt(", \"placement_nodata_max_mm\": %.9g", r.placement_nodata_max * 1e3) +
         ", \"findings\": " + quote(r.findings) + (i + 1 < results.size() ? "},\n" : "}\n");
  }
  return s + "  ]\n}\n";
}

}  // namespace vfix::regbench
