#include "sim/cartesian_stage.hpp"

namespace vfix::simdev {

void CartesianStage::step(double dt, const Vec3& v_cmd_W, const Vec3& f_ext_W, bool motors_on,
                          const StageParams& p) noexcept {
  if (!(dt > 0.0) || !(p.mass > 0.0)) return;
  if (motors_on) {
    p_ref_W_ += dt * v_cmd_W;
    // Anti-windup: past max_force / kp of following error the PD output is
    // saturated anyway. Without the clamp a stage blocked by a surface
    // would integrate its reference into the material for as long as it
    // is blocked, and spring forward when released.
    if (p.kp > 0.0) {
      const Vec3 err = p_ref_W_ - p_WT_;
      const double limit = p.max_force / p.kp;
      const double n = err.norm();
      if (n > limit) p_ref_W_ = p_WT_ + err * (limit / n);
    }
    f_motor_W_ = p.kp * (p_ref_W_ - p_WT_) + p.kd * (v_cmd_W - v_WT_W_);
    const double n = f_motor_W_.norm();
    if (n > p.max_force) {
      f_motor_W_ = p.max_force > 0.0 ? Vec3(f_motor_W_ * (p.max_force / n)) : Vec3::Zero();
    }
  } else {
    f_motor_W_.setZero();
  }
  // The controller is explicit (a sampled servo at the substep rate); the
  // physical viscous friction is implicit, stable for any value.
  v_WT_W_ = (v_WT_W_ + (dt / p.mass) * (f_motor_W_ + f_ext_W)) / (1.0 + dt * p.damping / p.mass);
  p_WT_ += dt * v_WT_W_;
  if (!motors_on) p_ref_W_ = p_WT_;
}

}  // namespace vfix::simdev
