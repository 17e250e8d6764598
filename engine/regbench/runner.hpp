// The registration benchmark's runner: registers every case (cases.hpp)
// with each of today's methods and judges the result against the truth
// (metrics.hpp). The "before" baseline the overlap-aware methods of issue 20
// must beat.
//
// Today's methods, as the code runs them at 82f24c7, and the reference:
//  - identity:  no registration, the a-priori model (a method must beat it;
//    it succeeds wherever the deformation is below 1 mm RMS in the region);
//  - cpd_rigid: `vfix register`'s default, reg::cpd_register with CpdMethod::rigid
//    and the CLI's defaults (scale on, w = 0, separate normalisation), the
//    scan as X and the model's vertices as Y;
//  - cpd:       `vfix register --method nonrigid`, the same with CpdMethod::nonrigid
//    (beta 2, lambda 2);
//  - surface:   the live update's path, reg::register_exploration with
//    reg::default_update_options() (contacts thinned to 1 mm, model cropped to
//    4 mm of the data on the a-priori vertices, rigid CPD, surface field).
// A registration that throws or reports an error counts as a failure (its
// moved vertices are the a-priori ones and `error` says why).
//
// [main] (allocates, runs registrations on `threads` workers each).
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
  int threads = 2;               // per registration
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
  std::string error;             // empty: the registration ran
  // What the registration said of itself (register/quality.hpp); the
  // identity is trustworthy by definition.
  bool trustworthy = true;
  std::string start_status;      // the rigid start's ("not_run" when none ran)
  std::string findings;          // codes of the untrustworthy findings, space-separated
};

CaseResult run_case(const Case& c, Method m, const BenchOptions& options);
// Every (case, method) in order; on_result after each.
std::vector<CaseResult> run_registration_bench(const BenchOptions& options,
                                               const std::function<void(const CaseResult&)>& on_result = {});

// The markdown report: a table per method, then success per family x method.
std::string format_report(std::span<const CaseResult> results, const BenchOptions& options);
std::string format_csv(std::span<const CaseResult> results);
std::string format_json(std::span<const CaseResult> results, const BenchOptions& options);

}  // namespace vfix::regbench
