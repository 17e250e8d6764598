#include "conform/check.hpp"

#include <array>

namespace vfix::conform {
namespace {

constexpr uint32_t kAll = kFixtures | kBehaviors | kDevices;
constexpr uint32_t kModels = kFixtures | kBehaviors;  // what evaluates

constexpr std::array<Check, 20> kChecks = {{
    {"descriptor-valid",
     "The library loads and its descriptor and parameter schema pass the loader's validation.", 0,
     kAll, false, &check_descriptor_valid},
    {"create-destroy",
     "Instances are created and destroyed with the defaults, with every value at its minimum and "
     "maximum, and with random in-range parameter sets.",
     0, kAll, true, &check_create_destroy},
    {"device-check",
     "A device's optional scene check (vfix.device-check/1) is static, accepts the defaults with no "
     "button rule, answers each button alike twice with a reason for a refusal, and truncates a "
     "reason to the buffer it is given.",
     0, kDevices, false, &check_device_check},
    {"rejects-out-of-range",
     "set_param refuses values below the minimum, above the maximum and NaN for every runtime "
     "parameter, with a message naming it, and the host refuses such creation values.",
     1, kAll, false, &check_rejects_out_of_range},
    {"realtime-evaluate",
     "evaluate makes no heap allocation, takes no lock and throws no exception across the "
     "workspace.",
     1, kModels, true, &check_realtime_evaluate, &check_realtime_evaluate_behavior,
     "enter and evaluate make no heap allocation, take no lock and throw no exception over "
     "random and smooth master/slave inputs."},
    {"finite-output",
     "NaN, infinite and huge (1e300) positions, velocities, orientations and times give only "
     "finite elements (or none), and the fixture recovers afterwards.",
     1, kModels, true, &check_finite_output, &check_finite_output_behavior,
     "For random valid master and slave states, slave forces and silent flags, the master force, "
     "the elements, the element count and the slave command's fields of its mode (NONE, "
     "SERVO_CP or ADMITTANCE) are finite and valid."},
    {"force-limit",
     "Every element keeps 0 <= k <= max_stiffness, 0 <= b <= max_damping, |a| <= max_force, a "
     "rotation frame and non-negative deadbands, and the count stays <= max_elements.",
     1, kModels, true, &check_force_limit, &check_force_limit_behavior,
     "|master_f_W| <= max_master_force, an admittance |f_des| <= max_slave_force, every element "
     "it writes has k <= max_stiffness and b <= max_damping, and it adds at most "
     "max_master_elements, with the defaults and random parameters."},
    {"deterministic",
     "Two fresh instances fed the same input sequence return bitwise-equal elements.", 1, kModels,
     true, &check_deterministic, &check_deterministic_behavior,
     "Two fresh instances fed the same sequence (enter, then evaluates) return bitwise-equal "
     "outputs and slave commands."},
    {"continuous",
     "Along small steps at rest the rendered force changes in size by at most the declared "
     "stiffness times the step (and turns by at most 15 degrees), except where a fixture flagged "
     "ENGAGES changes its element count.",
     1, kModels, true, &check_continuous, &check_continuous_behavior,
     "Along smooth master and slave trajectories the master force and the slave command's "
     "p_des and f_des change by bounded steps per tick (bounds from get_info), except right "
     "after enter."},
    {"passive",
     "Around closed paths near the surface, the curve and the origin, at 10 mm/s and 1 kHz, the "
     "fixture returns no more than 1 mJ of energy to the hand.",
     1, kFixtures, true, &check_passive, nullptr, {},
     "a fixture check: a behaviour's energy flows through the slave and the tissue, so its "
     "passivity belongs to a closed-loop test"},
    {"timing",
     "The 99th percentile of one evaluate on the reference mesh is within the budget (WARN over "
     "it; FAIL under --strict).",
     1, kModels, true, &check_timing, &check_timing_behavior,
     "The 99th percentile of one behaviour evaluate along smooth trajectories is within the "
     "budget (WARN over it; FAIL under --strict)."},
    {"param-thread-safety",
     "Runtime parameter updates while another thread evaluates give only outputs seen with the "
     "same values applied sequentially (no torn state), and no crash.",
     1, kModels, false, &check_param_thread_safety},
    {"no-slave",
     "Without a slave (VFIX_BEHAVIOR_NO_SLAVE, slave and out.slave NULL) enter and evaluate do "
     "not crash and give finite outputs, unless the behaviour declares NEEDS_SLAVE (SKIP).",
     1, kBehaviors, true, &check_no_slave},
    {"device-lifecycle",
     "Out-of-order lifecycle calls are refused; inactive reads and refuses commands; active "
     "takes a command of every declared mode; deactivate, reactivate and destroy while active.",
     1, kDevices, false, &check_device_lifecycle},
    {"device-realtime",
     "read and write make no heap allocation, take no lock and throw no exception over 2 s of "
     "1 kHz ticks through every declared command mode.",
     1, kDevices, false, &check_device_realtime},
    {"device-timing",
     "The 99th percentile of one tick's read plus write is within --device-budget-us (WARN over "
     "it; FAIL under --strict).",
     1, kDevices, false, &check_device_timing},
    {"device-zero-force",
     "The force the device reports it commands is zero after a NONE command and after "
     "deactivate, and within max_force for ten-times-the-limit and NaN commands.",
     1, kDevices, false, &check_device_zero_force},
    {"device-watchdog",
     "When the host stops writing, the device falls to zero force by itself within twice its "
     "watchdog, counts a silent trip, and takes the next command.",
     1, kDevices, false, &check_device_watchdog},
    {"device-lifecycle-status",
     "Out-of-order lifecycle calls return FAILURE (not ERROR) with the state unchanged, and "
     "cleanup returns an inactive device to unconfigured, from where it configures again (ABI "
     "2).",
     1, kDevices, false, &check_device_lifecycle_status},
    {"device-error-recovery",
     "After on_error on an active device commanding a force, the force is zero and commands are "
     "refused; on SUCCESS it configures, activates and takes a command again on the same "
     "instance (ABI 2).",
     1, kDevices, false, &check_device_error_recovery},
}};

}  // namespace

std::span<const Check> all_checks() { return kChecks; }

const Check* find_check(std::string_view id) {
  for (const Check& c : kChecks)
    if (c.id == id) return &c;
  return nullptr;
}

uint32_t kind_bit(uint32_t vfix_kind) noexcept {
  switch (vfix_kind) {
    case VFIX_KIND_FIXTURE: return kFixtures;
    case VFIX_KIND_BEHAVIOR: return kBehaviors;
    case VFIX_KIND_DEVICE: return kDevices;
    default: return 0;
  }
}

std::string kinds_text(uint32_t kinds) {
  std::string out;
  for (auto [bit, name] : {std::pair{kFixtures, "fixtures"}, {kBehaviors, "behaviours"},
                           {kDevices, "devices"}})
    if ((kinds & bit) != 0) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

std::string not_applicable(const Check& check, uint32_t vfix_kind) {
  const uint32_t bit = kind_bit(vfix_kind);
  if (bit == kBehaviors && !check.behavior_skip.empty()) return std::string(check.behavior_skip);
  std::string gets;
  for (const Check& c : kChecks)
    if ((c.kinds & bit) != 0) gets += (gets.empty() ? "" : ", ") + std::string(c.id);
  const std::string kind = bit == kFixtures ? "fixture" : bit == kBehaviors ? "behaviour" : "device";
  return "a check for " + kinds_text(check.kinds) + "; a " + kind + " plugin gets " +
         (gets.empty() ? std::string("none") : gets);
}

}  // namespace vfix::conform
