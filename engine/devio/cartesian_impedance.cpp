#include "devio/cartesian_impedance.hpp"

#include <cmath>
#include <cstring>

namespace vfix::devio {

namespace {

bool finite(const double* a, int n) noexcept {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(a[i])) return false;
  return true;
}

bool finite(const HalfPlaneGains& g) noexcept {
  return finite(g.P, 3) && finite(g.D, 3) && finite(g.Bias, 3) && finite(g.Deadband, 3);
}

void copy3(double* out, const double* in) noexcept {
  for (int i = 0; i < 3; ++i) out[i] = in[i];
}

// 0 - x, not -x: a zero gain stays +0 (what the JSON carries back).
void negate3(double* out, const double* in) noexcept {
  for (int i = 0; i < 3; ++i) out[i] = 0.0 - in[i];
}

}  // namespace

bool operator==(const CartesianImpedance& a, const CartesianImpedance& b) noexcept {
  // Plain doubles, no padding: bitwise equality is "the streamer would
  // receive the same numbers" (and -0 vs 0 counts as a change, harmlessly).
  return std::memcmp(&a, &b, sizeof a) == 0;
}

CartesianImpedance zero_impedance() noexcept { return CartesianImpedance{}; }

CartesianImpedance impedance_from_element(const vfix_vf_element& e) noexcept {
  CartesianImpedance ci;
  std::memcpy(ci.ForceOrientation, e.R_WC, sizeof ci.ForceOrientation);
  copy3(ci.ForcePosition, e.p_WC);
  negate3(ci.PositionPositive.P, e.k_pos);
  negate3(ci.PositionNegative.P, e.k_neg);
  negate3(ci.PositionPositive.D, e.b_pos);
  negate3(ci.PositionNegative.D, e.b_neg);
  copy3(ci.PositionPositive.Bias, e.a_pos);
  copy3(ci.PositionNegative.Bias, e.a_neg);
  copy3(ci.PositionPositive.Deadband, e.deadband_pos);
  copy3(ci.PositionNegative.Deadband, e.deadband_neg);
  return ci;
}

CartesianImpedance constant_force(const Vec3& f_W) noexcept {
  CartesianImpedance ci;
  for (int i = 0; i < 3; ++i) {
    ci.PositionPositive.Bias[i] = f_W[i];
    ci.PositionNegative.Bias[i] = f_W[i];
  }
  return ci;
}

bool impedance_finite(const CartesianImpedance& ci) noexcept {
  return finite(ci.ForceOrientation, 9) && finite(ci.ForcePosition, 3) &&
         finite(ci.TorqueOrientation, 9) && finite(ci.PositionPositive) &&
         finite(ci.PositionNegative) && finite(ci.OrientationPositive) &&
         finite(ci.OrientationNegative);
}

Vec3 impedance_force(const CartesianImpedance& ci, const Vec3& p_W, const Vec3& v_W) noexcept {
  if (!p_W.allFinite() || !v_W.allFinite() || !impedance_finite(ci)) return Vec3::Zero();
  const auto R_F = as_mat3(ci.ForceOrientation);
  // The controller writes ForceOrientation.Inverse(); for the rotation it
  // must be, that is the transpose.
  const Vec3 e_F = R_F.transpose() * (p_W - as_vec3(ci.ForcePosition));
  const Vec3 v_F = R_F.transpose() * v_W;
  Vec3 f_F;
  for (int i = 0; i < 3; ++i) {
    double e = e_F[i];
    const HalfPlaneGains& g = e > 0.0 ? ci.PositionPositive : ci.PositionNegative;
    if (e > 0.0) {
      e = e - std::fabs(g.Deadband[i]);
      if (e < 0.0) e = 0.0;
    } else {
      e = e + std::fabs(g.Deadband[i]);
      if (e > 0.0) e = 0.0;
    }
    f_F[i] = g.P[i] * e + g.D[i] * v_F[i] + g.Bias[i];
  }
  const Vec3 f_W = R_F * f_F;
  return f_W.allFinite() ? f_W : Vec3::Zero();
}

CiChoice choose_impedance(const vfix_device_command& cmd, const Vec3& p_W, const Vec3& v_W,
                          double max_force, double headroom) noexcept {
  CiChoice c;
  c.ci = zero_impedance();
  const double limit = std::isfinite(max_force) && max_force > 0.0 ? max_force : 0.0;
  auto stream = [&]() {
    const Vec3 f = as_vec3(cmd.f_T_W);
    if (!f.allFinite()) {
      c.refused = true;
      return;
    }
    const double n = f.norm();
    const Vec3 f_sat = n > limit ? Vec3(n > 0.0 ? Vec3(f * (limit / n)) : Vec3(Vec3::Zero())) : f;
    c.ci = constant_force(f_sat);
    c.kind = CiKind::kStream;
    c.predicted = f_sat.norm();
  };
  switch (cmd.mode) {
    case VFIX_CMD_NONE:
      return c;
    case VFIX_CMD_SERVO_CF:
      stream();
      return c;
    case VFIX_CMD_SERVO_CI: {
      // Exact and no element: no force at all, which zero says exactly.
      if ((cmd.ci_flags & VFIX_CI_EXACT) != 0 && cmd.ci_count == 0) return c;
      if ((cmd.ci_flags & VFIX_CI_EXACT) != 0 && cmd.ci_count == 1) {
        const CartesianImpedance ci = impedance_from_element(cmd.ci[0]);
        if (impedance_finite(ci)) {
          const Vec3 f = impedance_force(ci, p_W, v_W);
          const double n = f.norm();
          if (n <= headroom * limit) {
            c.ci = ci;
            c.kind = CiKind::kExact;
            c.predicted = n;
            return c;
          }
        }
      }
      c.fallback = true;
      stream();
      return c;
    }
    default:
      c.refused = true;
      return c;
  }
}

}  // namespace vfix::devio
