#include "sim/cartesian_stage.hpp"

namespace vfix::sim {

void CartesianStage::step(double dt, const Vec3& f_motor_W, const Vec3& f_ext_W,
                          const StageParams& p) noexcept {
  if (!(dt > 0.0) || !(p.mass > 0.0) || !f_motor_W.allFinite() || !f_ext_W.allFinite()) return;
  v_WT_W_ = (v_WT_W_ + (dt / p.mass) * (f_motor_W + f_ext_W)) / (1.0 + dt * p.damping / p.mass);
  p_WT_ += dt * v_WT_W_;
}

}  // namespace vfix::sim
