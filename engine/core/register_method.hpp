// The registration methods by name: one table for `vfix register --method`,
// the DSL's `update(..., method: ...)` and `vfix bench registration`. In core
// because the rooms that name a method (dsl, scene, cli) do not see register,
// and register reads its method from here (register/registration.hpp).
// docs/registration.md, "Methods", says what each does and how the benchmark
// chose the defaults.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace vfix {

enum class RegisterMethod : uint8_t {
  cpd_rigid,    // Myronenko's rigid CPD as the paper runs it: full overlap assumed
  cpd_affine,   // affine CPD, full overlap assumed
  cpd,          // non-rigid CPD (the paper's DReg, section 4): full overlap assumed
  rigid,        // robust rigid start + trimmed point-to-plane ICP, no scale
  surface,      // rigid start, crop by support, normal displacement field, support blend
  partial_cpd,  // rigid start, CPD with per-centroid mixture weights, support blend
  nicp,         // rigid start, trimmed non-rigid ICP with a compact 3-d field, support blend
};

struct RegisterMethodInfo {
  RegisterMethod method;
  const char* name;     // snake_case, as written in scripts and on the command line
  bool overlap_aware;   // models a scan that covers part of the moving set
  bool live;            // offered to update(), whose data always cover part of the organ
  const char* summary;  // one line for help texts
};

// [any] Every method, in the order above.
std::span<const RegisterMethodInfo> register_methods() noexcept;

// [any] The method of a name; '-' is read as '_', and the old CLI names map
// on: "nonrigid" and "non-rigid" -> cpd, "affine" -> cpd_affine.
std::optional<RegisterMethod> parse_register_method(std::string_view name) noexcept;

// [any] The table's entry; never null.
const RegisterMethodInfo& info(RegisterMethod m) noexcept;
inline const char* name(RegisterMethod m) noexcept { return info(m).name; }

// The defaults, set from the benchmark of partial scans (docs/registration.md,
// "Defaults, and how they were chosen"): nicp had the most successes on the
// tuning seed 2027 (44 % against surface's 34 %), and live it carries the
// bench-like exploration's path to 0.64 mm where surface leaves 1.50 mm.
inline constexpr RegisterMethod kDefaultCliMethod = RegisterMethod::nicp;
inline constexpr RegisterMethod kDefaultLiveMethod = RegisterMethod::nicp;

}  // namespace vfix
