#include "scene/mode_blend.hpp"

#include <algorithm>
#include <cmath>

namespace vfix::scene {

namespace {

bool moves(const vfix_device_command& c) noexcept {
  return c.mode == VFIX_CMD_SERVO_CP || c.mode == VFIX_CMD_ADMITTANCE;
}

bool finite3(const double* v) noexcept {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

double ramp_weight(double s) noexcept {
  if (!std::isfinite(s) || s >= 1.0) return 1.0;
  if (s <= 0.0) return 0.0;
  return s * s * (3.0 - 2.0 * s);
}

void blend_slave_command(const vfix_device_command& from, const vfix_device_command& to,
                         const SlaveAtSwitch& at_switch, double w,
                         vfix_device_command& out) noexcept {
  out = to;
  if (!(w < 1.0) || to.mode == VFIX_CMD_NONE || !moves(to)) return;
  w = std::max(0.0, w);
  const Vec3 p_from = moves(from) ? Vec3(as_vec3(from.p_des_WT)) : at_switch.p_WT;
  const Vec3 v_from = moves(from) ? Vec3(as_vec3(from.v_des_WT_W)) : Vec3(Vec3::Zero());
  const Vec3 p = (1.0 - w) * p_from + w * Vec3(as_vec3(to.p_des_WT));
  const Vec3 v = (1.0 - w) * v_from + w * Vec3(as_vec3(to.v_des_WT_W));
  store(p, out.p_des_WT);
  store(v, out.v_des_WT_W);
  if (to.mode == VFIX_CMD_ADMITTANCE) {
    const Vec3 n = as_vec3(to.n_d_W);
    const double n_norm = n.norm();
    double f_from = 0.0;
    if (from.mode == VFIX_CMD_ADMITTANCE) {
      f_from = from.f_des;
    } else if (n_norm > 0.0) {
      f_from = std::max(0.0, at_switch.f_applied_W.dot(n / n_norm));
    }
    out.f_des = (1.0 - w) * f_from + w * to.f_des;
  }
}

bool slave_command_finite(const vfix_device_command& c) noexcept {
  switch (c.mode) {
    case VFIX_CMD_NONE:
      return true;
    case VFIX_CMD_SERVO_CP:
      return finite3(c.p_des_WT) && finite3(c.v_des_WT_W);
    case VFIX_CMD_ADMITTANCE:
      return finite3(c.p_des_WT) && finite3(c.v_des_WT_W) && finite3(c.n_d_W) &&
             std::isfinite(c.f_des) && std::isfinite(c.admittance_gain);
    default:
      return false;
  }
}

}  // namespace vfix::scene
