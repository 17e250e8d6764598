// The registration benchmark's runner: registers every case (cases.hpp)
// with each method and judges the result against the truth (metrics.hpp).
//
// The methods: the identity (no registration, the a-priori model: a method
// must beat it; it succeeds wherever the deformation is below 1 mm RMS in
// the region) and every method of core/register_method.hpp, each through
// reg::register_sets with its defaults (RegisterOptions{}), the scan as the
// fixed set and the model's mesh as the moving surface. The rigid start is
// budgeted by evaluations only (BenchOptions::start_seconds = 0), so a case
// replays to the same figures on a loaded machine.
// A registration that throws or reports an error counts as a failure (its
// moved vertices are the a-priori ones and `error` says why).
//
// Threads: run_registration_bench [main] (allocates; runs the cases on
// `jobs` worker threads of its own, each registration on `threads` more);
// the format_* and summarise calls [any].
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "regbench/cases.hpp"
#include "regbench/metrics.hpp"

namespace vfix::regbench {

// The reference (identity: the a-priori model as it is) and every method of
// core/register_method.hpp, in its order, run through reg::register_sets.
enum class Method : uint8_t { identity, cpd_rigid, cpd_affine, cpd, rigid, surface, partial_cpd, nicp };
inline constexpr Method kMethods[] = {Method::identity, Method::cpd_rigid, Method::cpd_affine, Method::cpd,
                                      Method::rigid,    Method::surface,   Method::partial_cpd, Method::nicp};
const char* name(Method m) noexcept;
std::optional<Method> parse_method(std::string_view s) noexcept;  // core's names and aliases, and "identity"

struct BenchOptions {
  int cases = 100;
  uint64_t seed = 1;
  std::vector<Method> methods{std::begin(kMethods), std::end(kMethods)};
  std::optional<int> only_case;  // run this index alone
  // Cases run on this many threads at once (each case's methods in turn on
  // one of them); the results come back in case order, and a case's
  // figures do not depend on `jobs` (tested).
  int jobs = 2;
  // Worker threads per registration; 0: 1 when jobs > 1 (the cores are the
  // jobs'), else 2. Chosen from `jobs` as asked, not as the run's case
  // count clamps it, so that `--case i` replays case i of a full run with
  // the same threads.
  int threads = 0;
  // The rigid start's wall-clock cap (s); 0: none, the start is budgeted by
  // its evaluations alone, so that a case replays to the same figures on a
  // loaded machine.
  double start_seconds = 0;
  CaseOptions case_options;
  SuccessRule rule;
};

struct CaseResult {
  CaseSpec spec;
  Method method = Method::cpd_rigid;
  Judgement judgement;
  double seconds = 0;            // wall time of the registration
  // The process's CPU time over the registration (all its threads), which
  // a loaded machine does not inflate as it does the wall time; NaN with
  // jobs > 1, where the process's CPU is the other cases' too.
  double cpu_seconds = 0;
  std::string error;             // empty: the registration ran
  // What the registration said of itself (register/quality.hpp); the
  // identity is trustworthy by definition.
  bool trustworthy = true;
  std::string start_status;      // the rigid start's ("not_run" when none ran)
  std::string findings;          // the findings' codes, space-separated; a warning's with a leading '~'
  // The placement's justification (QualityReport): the a-priori candidate's
  // cost over the kept one's (0: none compared), and the placement's motion
  // of the vertices without data, max and RMS, m.
  double placement_cost_ratio = 0;
  double placement_nodata_max = 0, placement_nodata_rms = 0;
  double start_cost = 0;         // m^2, the rigid start's cost at its pose (0: none ran)
};

// The registration's threads as options gives them (threads, or its default by jobs).
int registration_threads(const BenchOptions& options) noexcept;

// The conditions of the issue's run-time goal ("at most 2 s per case at
// 2 000 scan points on this 2-core machine"): one case at a time, 2 threads
// per registration, 2 000 points. Only a run under them judges the goal;
// `vfix bench registration --timing` is one (10 cases).
inline constexpr int kTimingPoints = 2000;
inline constexpr int kTimingThreads = 2;
inline constexpr int kTimingCases = 10;
bool timing_conditions(const BenchOptions& options) noexcept;

CaseResult run_case(const Case& c, Method m, const BenchOptions& options);
// Every (case, method), in case order and each case's methods in
// options.methods' order, whatever `jobs` is. on_result is called on the
// calling thread, once per result and in that order, as the cases finish
// (with jobs > 1 a case's results come together once the case is done).
// A case that cannot be built (make_case throws) stops the run: the
// exception is rethrown here once the workers have stopped.
std::vector<CaseResult> run_registration_bench(const BenchOptions& options,
                                               const std::function<void(const CaseResult&)>& on_result = {});

// One method's figures over a run (mm, s, counts), as the table, the goals
// and the plots give them.
struct MethodSummary {
  Method method = Method::identity;
  int cases = 0, successes = 0, errors = 0, trusted = 0, misled = 0, cautious = 0;
  double success_rate = 0;                       // successes / cases
  double e_in_median = 0, e_in_p90 = 0;          // mm
  double e_in_normal_median = 0, e_in_tangential_median = 0, e0_in_median = 0;  // mm
  // e_out / e0_out over the cases whose a-priori outside error is at least
  // kRatioFloor (the ratio of a near-zero e0_out says nothing); NaN if none.
  int ratio_cases = 0;
  double ratio_median = 0, ratio_max = 0;
  // e_out - e0_out (mm): over every case, and over the others alone (those
  // with e0_out < kRatioFloor, judged by this absolute excess; NaN if none).
  double excess_max = 0, small_excess_max = 0;
  int small_cases = 0;
  double time_median = 0, time_p95 = 0, time_max = 0;  // s, wall per registration
  double cpu_median = 0, cpu_p95 = 0;                  // s, CPU per registration; NaN if not measured
};
inline constexpr double kRatioFloor = 0.1e-3;  // m

MethodSummary summarise(std::span<const CaseResult> results, Method m);

// The goals (benchmark figures, not timed tests), per method.
struct Goals {
  double success_rate = 0.95;     // at least
  double e_in_median = 0.5;       // mm, at most
  double outside_ratio = 1.1;     // e_out / e0_out at most, where e0_out >= kRatioFloor
  double seconds = 2.0;           // p95 wall per registration at most, under timing_conditions
};
enum class Verdict : uint8_t { met, not_met, not_judged };
const char* name(Verdict v) noexcept;  // "met", "NOT met", "not judged"
struct GoalCheck {
  Verdict success = Verdict::not_judged, e_in = Verdict::not_judged, outside = Verdict::not_judged,
          time = Verdict::not_judged;
  bool all_met() const noexcept;
};
// outside: the ratio where it is defined and, for the cases with e0_out <
// kRatioFloor, the success rule's absolute tolerance (options.rule). time:
// not_judged unless timing_conditions(options).
GoalCheck check_goals(const MethodSummary& s, const BenchOptions& options, const Goals& goals = {});

// The markdown report: a table per method, success per family x method,
// then the goals, met or not, per method.
std::string format_report(std::span<const CaseResult> results, const BenchOptions& options);
std::string format_csv(std::span<const CaseResult> results);
std::string format_json(std::span<const CaseResult> results, const BenchOptions& options);

}  // namespace vfix::regbench
