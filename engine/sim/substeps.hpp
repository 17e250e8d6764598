// How a simulator covers the time between two reads: equal substeps of at
// most kMaxSubstep, so its integrators see the same step size whether the
// loop runs at 100 Hz or 20 kHz.
#pragma once

#include <cmath>

namespace vfix::sim {

// 0.1 ms keeps omega*dt at most 0.25 for the stiffest spring the devices'
// parameter ranges allow (slave: sqrt((kp + contact) / m) <= 2450 rad/s;
// master: <= 320 rad/s), well inside semi-implicit Euler's limit of 2.
inline constexpr double kMaxSubstep = 1e-4;  // s

// A longer gap (a stalled loop, a debugger) is not integrated in full: the
// last kMaxAdvance of it is, so one read stays bounded in time (1000
// substeps) while the state stays physical.
inline constexpr double kMaxAdvance = 0.1;  // s

struct SubstepPlan {
  int count;      // 0 when no time passes
  double dt;      // s, count * dt == the interval simulated
  double skipped; // s, the part of the interval not integrated
};

inline SubstepPlan plan_substeps(double interval) noexcept {
  if (!(interval > 0.0) || !std::isfinite(interval)) return SubstepPlan{0, 0.0, 0.0};
  const double simulated = interval < kMaxAdvance ? interval : kMaxAdvance;
  // The 1e-9 keeps 1 ms from becoming 11 substeps through rounding.
  int count = static_cast<int>(std::ceil(simulated / kMaxSubstep - 1e-9));
  if (count < 1) count = 1;
  return SubstepPlan{count, simulated / count, interval - simulated};
}

}  // namespace vfix::sim
