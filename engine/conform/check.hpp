// The check registry: every conformance check, its kebab-case id, its
// one-sentence description and where it applies. The checks run in child
// processes (runner.hpp); a check's function sees only its Context.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "conform/options.hpp"
#include "conform/reference.hpp"
#include "conform/result.hpp"
#include "conform/subject.hpp"

namespace vfix::conform {

struct Context {
  const Options& options;
  const Reference& ref;
  const Subject& subject;
};

using CheckFn = CheckResult (*)(const Context&);

struct Check {
  std::string_view id;           // kebab-case
  std::string_view description;  // one sentence
  int level;                     // the lowest strictness level that runs it
  bool devices;                  // also run on device plugins
  bool randomised;               // its samples come from the seed
  CheckFn run;
};

// In the order they run (descriptor-valid first).
std::span<const Check> all_checks();
const Check* find_check(std::string_view id);

// The check functions, one file each (check_<id>.cpp).
CheckResult check_descriptor_valid(const Context& c);
CheckResult check_create_destroy(const Context& c);
CheckResult check_rejects_out_of_range(const Context& c);
CheckResult check_realtime_evaluate(const Context& c);
CheckResult check_finite_output(const Context& c);
CheckResult check_force_limit(const Context& c);
CheckResult check_deterministic(const Context& c);
CheckResult check_continuous(const Context& c);
CheckResult check_passive(const Context& c);
CheckResult check_timing(const Context& c);
CheckResult check_param_thread_safety(const Context& c);

}  // namespace vfix::conform
