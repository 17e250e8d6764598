#include "sim/slave_mlc.hpp"

namespace vfix::simdev {

Vec3 mlc_velocity(const SlaveCommand& cmd, const Vec3& p_WT, const Vec3& f_meas_T_W,
                  const MlcGains& gains) noexcept {
  Vec3 v = Vec3::Zero();
  switch (cmd.mode) {
    case SlaveMode::kStop:
      return v;
    case SlaveMode::kServoCp:
      v = cmd.v_ff_W + gains.rr_gain * (cmd.p_des_W - p_WT);
      break;
    case SlaveMode::kAdmittance: {
      const Vec3 v_rr = cmd.v_ff_W + gains.rr_gain * (cmd.p_des_W - p_WT);
      const Vec3& n = cmd.n_d_W;
      // Motion only across n_d, force only along it (r = 1 of the paper's
      // m = 3): otherwise the position loop would fight the force loop.
      const double f_applied = -f_meas_T_W.dot(n);
      v = v_rr - n * n.dot(v_rr) + n * (cmd.admittance_gain * (cmd.f_des - f_applied));
      break;
    }
  }
  const double speed = v.norm();
  if (speed > gains.velocity_limit) {
    v = gains.velocity_limit > 0.0 ? Vec3(v * (gains.velocity_limit / speed)) : Vec3::Zero();
  }
  return v;
}

}  // namespace vfix::simdev
