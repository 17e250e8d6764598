#include "control/pd_motion_loop.hpp"

#include <cmath>

namespace vfix::control {

Vec3 PdMotionLoop::force(const Vec3& p_cmd_WT, const Vec3& v_cmd_WT_W, const Vec3& p_WT,
                         const Vec3& v_WT_W) const noexcept {
  saturated_ = false;
  const double f_max = gains_.force_limit;
  if (!std::isfinite(f_max) || !(f_max > 0.0)) return Vec3::Zero();
  Vec3 f = gains_.kp.cwiseProduct(p_cmd_WT - p_WT) + gains_.kd.cwiseProduct(v_cmd_WT_W - v_WT_W);
  if (!f.allFinite()) return Vec3::Zero();
  const double n = f.norm();
  if (n > f_max) {
    f *= f_max / n;
    saturated_ = true;
    if (!f.allFinite()) return Vec3::Zero();
  }
  return f;
}

}  // namespace vfix::control
