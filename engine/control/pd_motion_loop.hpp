// A simulated low-level controller (LLC) for a Cartesian slave: the PD
// motion servo under Fig. 3's "PD Inverse Dynamics Motion Controller",
// without the inverse dynamics (a Cartesian stage's axes are decoupled
// point masses, so the mass matrix is a constant the gains absorb):
//
//   f_motor = kp (p_cmd - p) + kd (v_cmd - v),  |f_motor| <= f_max
//
// It lets a simulated stage close the loop around SlaveController's
// (v_cmd, p_cmd). The real slave has its own LLC; this class is for
// simulation and tests: engine/sim's SlaveModel drives its CartesianStage
// with it, every 0.1 ms substep.
//
// Thread: [haptic-thread] or a simulation thread; stateless apart from its
// gains, noexcept, allocation-free.
#pragma once

#include <vfix/frames.hpp>

namespace vfix::control {

struct PdGains {
  Vec3 kp = Vec3::Zero();  // N/m, per W axis, >= 0
  Vec3 kd = Vec3::Zero();  // N*s/m, per W axis, >= 0
  double force_limit = 0;  // N, motor force limit (norm); <= 0 or non-finite: no force

  static PdGains uniform(double kp, double kd, double force_limit) noexcept {
    return {Vec3::Constant(kp), Vec3::Constant(kd), force_limit};
  }
};

class PdMotionLoop {
 public:
  explicit PdMotionLoop(const PdGains& gains = {}) noexcept : gains_(gains) {}
  void set_gains(const PdGains& gains) noexcept { gains_ = gains; }
  const PdGains& gains() const noexcept { return gains_; }

  // The motor force on the stage, W axes. Saturated by norm, direction kept
  // (per-axis clipping would bend the path). Any non-finite input or gain
  // gives zero force: an unpowered stage coasts, a NaN one would fly.
  Vec3 force(const Vec3& p_cmd_WT, const Vec3& v_cmd_WT_W, const Vec3& p_WT,
             const Vec3& v_WT_W) const noexcept;

  // True when the last force() call saturated.
  bool saturated() const noexcept { return saturated_; }

 private:
  PdGains gains_;
  mutable bool saturated_ = false;
};

}  // namespace vfix::control
