#include "control/slave_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vfix::control {
namespace {

bool finite(double x) noexcept { return std::isfinite(x); }

void require(bool ok, const char* name, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("slave controller: ") + name + " must be " + rule);
}

// Scales v down to norm `limit` keeping its direction (clipping per axis
// would turn the command into a different direction). True when it did.
bool limit_norm(Vec3& v, double limit) noexcept {
  double n = v.norm();
  // Components near 1e154 overflow the squared norm; stableNorm does not.
  if (!std::isfinite(n)) n = v.stableNorm();
  if (!(n > limit)) return false;
  v *= limit / n;
  if (!v.allFinite()) v.setZero();  // unreachable for finite v; the safe reading
  return true;
}

}  // namespace

SlaveSetpoint SlaveSetpoint::admittance(const Vec3& p_des_WT, const Vec3& v_des_WT_W,
                                        const Vec3& n_d_W, double f_des,
                                        double admittance_gain) noexcept {
  SlaveSetpoint s;
  s.mode = SlaveMode::kAdmittance;
  s.p_des_WT = p_des_WT;
  s.v_des_WT_W = v_des_WT_W;
  s.admittance_gain = admittance_gain;
  const double n = n_d_W.stableNorm();
  if (n > 0.0 && std::isfinite(n)) {
    s.force_dirs_W[0] = n_d_W / n;
    s.force_dir_count = 1;
    s.f_des_W = f_des * s.force_dirs_W[0];
  } else if (!n_d_W.allFinite() || !finite(f_des)) {
    // Keep the corruption visible to update(), which holds on it; a
    // silently dropped n_d would turn a force command into pure motion.
    s.force_dirs_W[0] = n_d_W;
    s.force_dir_count = 1;
    s.f_des_W = Vec3::Constant(f_des);
  }
  return s;
}

SlaveSetpoint SlaveSetpoint::motion(const Vec3& p_des_WT, const Vec3& v_des_WT_W) noexcept {
  SlaveSetpoint s;
  s.mode = SlaveMode::kMotion;
  s.p_des_WT = p_des_WT;
  s.v_des_WT_W = v_des_WT_W;
  return s;
}

SlaveController::SlaveController(const SlaveControllerParams& params) { set_params(params); }

void SlaveController::set_params(const SlaveControllerParams& p) {
  require(p.k_rr.allFinite() && (p.k_rr.array() >= 0.0).all(), "k_rr", "finite and >= 0 (1/s)");
  require(finite(p.admittance_gain) && p.admittance_gain >= 0.0, "admittance_gain",
          "finite and >= 0 (m/(N*s))");
  require(finite(p.force_integral_gain) && p.force_integral_gain >= 0.0, "force_integral_gain",
          "finite and >= 0 (m/(N*s^2))");
  require(finite(p.force_integral_limit) && p.force_integral_limit >= 0.0,
          "force_integral_limit", "finite and >= 0 (N*s)");
  require(finite(p.velocity_limit) && p.velocity_limit > 0.0, "velocity_limit",
          "finite and > 0 (m/s)");
  require(finite(p.force_limit) && p.force_limit > 0.0, "force_limit", "finite and > 0 (N)");
  require(finite(p.max_following_error) && p.max_following_error > 0.0, "max_following_error",
          "finite and > 0 (m)");
  params_ = p;
}

void SlaveController::reset(const Vec3& p_WT) noexcept {
  integral_W_.setZero();
  primed_ = p_WT.allFinite();
  p_cmd_WT_ = primed_ ? p_WT : Vec3::Zero();
}

SlaveControlOutput SlaveController::hold(uint32_t flags) const noexcept {
  SlaveControlOutput out;
  out.p_cmd_WT = p_cmd_WT_;
  out.flags = kHeld | flags;
  return out;
}

SlaveControlOutput SlaveController::update(const SlaveSetpoint& sp, const SlaveMeasurement& m,
                                           double dt) noexcept {
  // --- Inputs. Any NaN/inf anywhere the tick would read gives the hold
  // command: a corrupt sample must stop the slave at the tissue, not move it.
  const bool measurement_ok = m.p_WT.allFinite() && m.f_meas_T_W.allFinite();
  if (!primed_ && m.p_WT.allFinite()) reset(m.p_WT);
  if (!finite(dt) || !(dt > 0.0) || !measurement_ok) return hold(kNonFiniteInput);
  if (sp.mode == SlaveMode::kHold) return hold(0);
  if (sp.mode != SlaveMode::kMotion && sp.mode != SlaveMode::kAdmittance) {
    return hold(kNonFiniteInput);  // an undefined mode value: corrupt input
  }
  const bool admittance = sp.mode == SlaveMode::kAdmittance;
  const int r = admittance ? sp.force_dir_count : 0;
  bool setpoint_ok = sp.p_des_WT.allFinite() && sp.v_des_WT_W.allFinite() && r >= 0 && r <= 3;
  if (admittance) {
    setpoint_ok = setpoint_ok && sp.f_des_W.allFinite() && finite(sp.admittance_gain);
    for (int j = 0; setpoint_ok && j < r; ++j) setpoint_ok = sp.force_dirs_W[j].allFinite();
  }
  if (!setpoint_ok) return hold(kNonFiniteInput);

  SlaveControlOutput out;
  const Vec3& p_WT = m.p_WT;

  // --- Projection, eq. (1): Omega onto range(N), Omega_bar = I - Omega.
  const MotionForceProjection proj =
      make_projection(std::span<const Vec3>(sp.force_dirs_W.data(), static_cast<size_t>(r)));
  const Mat3& omega = proj.omega_W;
  const Mat3 omega_bar = proj.omega_bar_W();
  out.rank = proj.rank;

  // --- Resolved rates (Fig. 3 "Resolved Rates Algorithm", ref. [26]):
  // velocity toward x_des, per-axis gain, plus the feed-forward.
  const Vec3 v_m = sp.v_des_WT_W + params_.k_rr.cwiseProduct(sp.p_des_WT - p_WT);

  // --- Force limit on the command: never ask for more than f_max. Scaling
  // keeps the direction of a multi-direction force command.
  Vec3 f_des_W = omega * sp.f_des_W;
  if (limit_norm(f_des_W, params_.force_limit)) out.flags |= kForceLimited;
  out.f_cmd_W = f_des_W;

  // --- Admittance with PI (Fig. 3 "Admittance Slave Controller" and the
  // LLC's "PI Force Controller", moved here: see the header). The error is
  // taken in range(N) only: a force across n_d (friction, a lateral push)
  // must not move the slave along n_d, and is no business of the force loop.
  const Vec3 f_applied_W = -m.f_meas_T_W;
  const Vec3 e_f = omega * (f_des_W - f_applied_W);
  out.e_f_W = e_f;
  const double k_a = sp.admittance_gain > 0.0 ? sp.admittance_gain : params_.admittance_gain;
  const double k_i = params_.force_integral_gain;
  // When n_d turns, the integral's old part across the new n_d would push
  // a motion-controlled direction: keep only its part in range(N).
  const Vec3 integral_W = omega * integral_W_;
  const Vec3 v_f = k_a * e_f + k_i * integral_W;

  // --- Hybrid combination, Fig. 3's "Motion Force Projection".
  out.v_motion_W = omega_bar * v_m;
  out.v_force_W = omega * v_f;
  Vec3 v = out.v_motion_W + out.v_force_W;
  // Finite inputs can still overflow (|x_des| near 1e308): hold, never limit
  // an inf into a made-up direction.
  if (!v.allFinite()) return hold(kNonFiniteInput);

  // --- Refuse to push harder than f_max. The command is already bounded,
  // but motion along a non-force direction (or r = 0, pure servo_cp) can
  // still press into tissue: when the probe applies more than f_max, remove
  // the part of v that moves further along the applied force. Moving away
  // or sideways stays allowed.
  const double f_applied = f_applied_W.norm();
  if (f_applied > params_.force_limit) {
    const Vec3 u = f_applied_W / f_applied;
    const double into = u.dot(v);
    if (into > 0.0) v -= into * u;
    out.flags |= kOverForce;
  }

  // --- Velocity limit (norm, direction kept).
  if (limit_norm(v, params_.velocity_limit)) out.flags |= kVelocityLimited;

  // --- Anti-windup by conditional integration: while the output is
  // saturated, integrating an error that asks for more of the same would only
  // store a push the slave cannot deliver and release it as overshoot later.
  // Then the magnitude clamp, a last bound whatever happens.
  Vec3 next_integral = integral_W;
  if (k_i > 0.0 && proj.rank > 0) {
    const bool saturated = (out.flags & (kVelocityLimited | kOverForce)) != 0;
    if (saturated && e_f.dot(v) > 0.0) {
      out.flags |= kIntegratorFrozen;
    } else {
      next_integral += dt * e_f;
    }
    if (limit_norm(next_integral, params_.force_integral_limit)) out.flags |= kIntegratorClamped;
  } else {
    next_integral.setZero();
  }

  // --- Desired position for the LLC: integrate v_cmd, bounded to
  // max_following_error from the measured position. A blocked slave (tissue,
  // a joint limit) would otherwise wind its reference into the tissue and
  // spring forward when released.
  Vec3 p_cmd = p_cmd_WT_ + dt * v;
  const Vec3 lag = p_cmd - p_WT;
  const double lag_norm = lag.norm();
  if (lag_norm > params_.max_following_error) {
    p_cmd = p_WT + lag * (params_.max_following_error / lag_norm);
    out.flags |= kFollowingClamped;
  }

  // Finite inputs can still overflow (|p_des| near 1e308): never output it.
  if (!v.allFinite() || !p_cmd.allFinite() || !next_integral.allFinite() ||
      !out.f_cmd_W.allFinite()) {
    return hold(kNonFiniteInput);
  }
  integral_W_ = next_integral;
  p_cmd_WT_ = p_cmd;
  out.v_cmd_WT_W = v;
  out.p_cmd_WT = p_cmd;
  return out;
}

}  // namespace vfix::control
