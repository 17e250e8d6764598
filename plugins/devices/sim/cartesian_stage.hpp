// A Cartesian (XYZ) stage: a point mass with viscous guide friction, moved
// by motors under a PD low-level controller that tracks a position
// reference integrated from the commanded velocity.
#pragma once

#include <vfix/frames.hpp>

namespace vfix::simdev {

struct StageParams {
  double mass = 1.0;       // kg, moving mass (carriage, sensor, probe)
  double damping = 0.0;    // N*s/m, viscous friction of guides and screws
  double kp = 0.0;         // N/m, low-level position gain
  double kd = 0.0;         // N*s/m, low-level velocity gain
  double max_force = 0.0;  // N, motor force limit (norm)
};

class CartesianStage {
 public:
  void reset(const Vec3& p_WT) noexcept {
    p_WT_ = p_WT;
    p_ref_W_ = p_WT;
    v_WT_W_.setZero();
    f_motor_W_.setZero();
  }

  // One substep of dt. With motors off the stage coasts (zero motor force)
  // and the reference follows it, so switching them on is bumpless.
  void step(double dt, const Vec3& v_cmd_W, const Vec3& f_ext_W, bool motors_on,
            const StageParams& p) noexcept;

  const Vec3& p_WT() const noexcept { return p_WT_; }
  const Vec3& v_WT_W() const noexcept { return v_WT_W_; }
  const Vec3& p_ref_W() const noexcept { return p_ref_W_; }
  const Vec3& motor_force_W() const noexcept { return f_motor_W_; }

 private:
  Vec3 p_WT_ = Vec3::Zero();
  Vec3 v_WT_W_ = Vec3::Zero();
  Vec3 p_ref_W_ = Vec3::Zero();
  Vec3 f_motor_W_ = Vec3::Zero();
};

}  // namespace vfix::simdev
