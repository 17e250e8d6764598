// The check registry: every conformance check, its kebab-case id, its
// one-sentence description and the plugin kinds it applies to (a check
// whose meaning carries over to behaviours keeps its id and has a
// behaviour version of its own). The checks run in child
// processes (runner.hpp); a check's function sees only its Context.
#pragma once

#include <cstdint>
#include <span>
#include <string>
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

// Check::kinds bits.
inline constexpr uint32_t kFixtures = 1u, kBehaviors = 2u, kDevices = 4u;

struct Check {
  std::string_view id;           // kebab-case
  std::string_view description;  // one sentence
  int level;                     // the lowest strictness level that runs it
  uint32_t kinds;                // kFixtures | kBehaviors | kDevices it applies to
  bool randomised;               // its samples come from the seed
  CheckFn run;                   // fixtures and devices (and behaviours when `behavior` is null)
  CheckFn behavior = nullptr;    // the behaviour version, when it differs
  std::string_view behavior_description = {};  // one sentence, when it differs
  std::string_view behavior_skip = {};  // why it does not apply to behaviours, when it does not
};

// In the order they run (descriptor-valid first).
std::span<const Check> all_checks();
const Check* find_check(std::string_view id);

// The Check::kinds bit of a vfix_kind (0 for an unknown one).
uint32_t kind_bit(uint32_t vfix_kind) noexcept;
// "fixtures, behaviours, devices": the kinds of a Check::kinds mask.
std::string kinds_text(uint32_t kinds);
// Why `check` does not apply to a plugin of `vfix_kind`, for its SKIP.
std::string not_applicable(const Check& check, uint32_t vfix_kind);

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

// The devices' own (check_device_<id>.cpp).
CheckResult check_device_lifecycle(const Context& c);
CheckResult check_device_realtime(const Context& c);
CheckResult check_device_timing(const Context& c);
CheckResult check_device_zero_force(const Context& c);
CheckResult check_device_watchdog(const Context& c);
CheckResult check_device_lifecycle_status(const Context& c);
CheckResult check_device_error_recovery(const Context& c);
CheckResult check_device_check(const Context& c);

// The behaviour versions (check_<id>_behavior.cpp) and the behaviours' own.
CheckResult check_realtime_evaluate_behavior(const Context& c);
CheckResult check_finite_output_behavior(const Context& c);
CheckResult check_force_limit_behavior(const Context& c);
CheckResult check_deterministic_behavior(const Context& c);
CheckResult check_continuous_behavior(const Context& c);
CheckResult check_timing_behavior(const Context& c);
CheckResult check_no_slave(const Context& c);

}  // namespace vfix::conform
