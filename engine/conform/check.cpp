#include "conform/check.hpp"

#include <array>

namespace vfix::conform {
namespace {

constexpr std::array<Check, 11> kChecks = {{
    {"descriptor-valid",
     "The library loads and its descriptor and parameter schema pass the loader's validation.", 0,
     true, false, &check_descriptor_valid},
    {"create-destroy",
     "Instances are created and destroyed with the defaults, with every value at its minimum and "
     "maximum, and with random in-range parameter sets.",
     0, true, true, &check_create_destroy},
    {"rejects-out-of-range",
     "set_param refuses values below the minimum, above the maximum and NaN for every runtime "
     "parameter, with a message naming it, and the host refuses such creation values.",
     1, true, false, &check_rejects_out_of_range},
    {"realtime-evaluate",
     "evaluate makes no heap allocation, takes no lock and throws no exception across the "
     "workspace.",
     1, false, true, &check_realtime_evaluate},
    {"finite-output",
     "NaN, infinite and huge (1e300) positions, velocities, orientations and times give only "
     "finite elements (or none), and the fixture recovers afterwards.",
     1, false, true, &check_finite_output},
    {"force-limit",
     "Every element keeps 0 <= k <= max_stiffness, 0 <= b <= max_damping, |a| <= max_force, a "
     "rotation frame and non-negative deadbands, and the count stays <= max_elements.",
     1, false, true, &check_force_limit},
    {"deterministic",
     "Two fresh instances fed the same input sequence return bitwise-equal elements.", 1, false,
     true, &check_deterministic},
    {"continuous",
     "Along small steps at rest the rendered force changes in size by at most the declared "
     "stiffness times the step (and turns by at most 15 degrees), except where a fixture flagged "
     "ENGAGES changes its element count.",
     1, false, true, &check_continuous},
    {"passive",
     "Around closed paths near the surface, the curve and the origin, at 10 mm/s and 1 kHz, the "
     "fixture returns no more than 1 mJ of energy to the hand.",
     1, false, true, &check_passive},
    {"timing",
     "The 99th percentile of one evaluate on the reference mesh is within the budget (WARN over "
     "it; FAIL under --strict).",
     1, false, true, &check_timing},
    {"param-thread-safety",
     "Runtime parameter updates while another thread evaluates give only outputs seen with the "
     "same values applied sequentially (no torn state), and no crash.",
     1, false, false, &check_param_thread_safety},
}};

}  // namespace

std::span<const Check> all_checks() { return kChecks; }

const Check* find_check(std::string_view id) {
  for (const Check& c : kChecks)
    if (c.id == id) return &c;
  return nullptr;
}

}  // namespace vfix::conform
