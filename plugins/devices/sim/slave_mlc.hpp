// The slave's mid-level controller (the paper's Fig. 3, basic version):
// a resolved-rates velocity toward x_des plus, along the force-controlled
// direction n_d, an admittance velocity driven by the force error.
// The full hybrid motion/force projection and the PI force loop belong to
// control/ and replace this later.
#pragma once

#include <vfix/frames.hpp>

namespace vfix::simdev {

enum class SlaveMode { kStop, kServoCp, kAdmittance };

struct SlaveCommand {
  SlaveMode mode = SlaveMode::kStop;
  Vec3 p_des_W = Vec3::Zero();     // m
  Vec3 v_ff_W = Vec3::Zero();      // m/s, feed-forward
  Vec3 n_d_W = Vec3::Zero();       // unit or zero
  double f_des = 0.0;              // N, force the probe should apply along n_d
  double admittance_gain = 0.0;    // m/(N*s)
};

struct MlcGains {
  double rr_gain = 0.0;         // 1/s, resolved-rates gain
  double velocity_limit = 0.0;  // m/s, bound on |commanded velocity|
};

// Commanded velocity of the stage. f_meas_T_W is the sensor's reading of
// the force the environment exerts on the probe; the probe applies its
// opposite, so the force along n_d that the admittance regulates is
// -f_meas.n_d (pushing into a surface along n_d reads as a force against
// n_d). Bounded by the velocity limit in norm, direction kept.
Vec3 mlc_velocity(const SlaveCommand& cmd, const Vec3& p_WT, const Vec3& f_meas_T_W,
                  const MlcGains& gains) noexcept;

}  // namespace vfix::simdev
