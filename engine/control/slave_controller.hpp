// The slave's mid-level controller (MLC) of the paper's Section 2.1 and
// Fig. 3 (Vanderbilt Cartesian robot), run once per tick (1 kHz):
//
//   resolved rates    v_m = v_des + K_rr (x_des - x)                 [26]
//   admittance (PI)   v_f = K_a e_f + K_i integral(e_f) dt,
//                     e_f = Omega (f_des - f_applied)
//   projection        v   = (I - Omega) v_m + Omega v_f              eq. (1)
//   limits            |v| <= v_max; |f_des| <= f_max; no push past f_max
//   output            v_cmd and p_cmd += v_cmd dt for the low-level
//                     controller, and f_cmd = Omega f_des (Fig. 3's f_cmd_perp)
//
// Deviation from Fig. 3, and why: the paper's PI force controller sits in
// the LLC; here it is in the MLC as the integral of the admittance, so that a
// slave whose LLC is a plain motion servo (the dVRK's servo_cp, a Simulink
// position loop, the simulated stage) still gets zero steady-state force
// error against friction, sensor-free tracking error and moving tissue. The
// force feed-forward f_cmd is output as well, for an LLC that has its own
// force loop.
//
// Sign convention (docs/architecture.md): f_meas_T_W (measured_cf) is the
// force the environment exerts on the tool; the probe applies its opposite,
// f_applied_W = -f_meas_T_W. For r = 1 the setpoint f_des is the force the
// probe applies along n_d, so e_f = (f_des + f_meas . n_d) n_d and the
// admittance velocity is K_a (f_des + f_meas . n_d) n_d, as sim_slave's.
//
// Thread: construct and set_params on the [main-thread] (they may throw on
// bad parameters); update() and reset() on the [haptic-thread]: noexcept,
// no allocation, no locks, fixed work. One instance per slave, not shared
// between threads.
#pragma once

#include "control/projection.hpp"

#include <vfix/frames.hpp>

#include <array>
#include <cstdint>

namespace vfix::control {

// What TeleOp asks of the slave (the ABI's VFIX_CMD_STOP / SERVO_CP /
// ADMITTANCE, see vfix_device_command).
enum class SlaveMode : uint32_t {
  kHold,        // zero velocity, p_cmd frozen
  kMotion,      // resolved rates only (servo_cp), every direction motion-controlled
  kAdmittance,  // hybrid motion/force with r = force_dir_count directions
};

struct SlaveSetpoint {
  SlaveMode mode = SlaveMode::kHold;
  Vec3 p_des_WT = Vec3::Zero();    // m, x_des
  Vec3 v_des_WT_W = Vec3::Zero();  // m/s, feed-forward velocity
  // N = [force_dirs_W[0..force_dir_count)]: need not be unit or independent
  // (see projection.hpp); count 0 in kAdmittance is pure motion control.
  std::array<Vec3, 3> force_dirs_W{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  int force_dir_count = 0;
  // N, the force the probe should apply to the environment, W axes. Only its
  // component in range(N) is used (Omega f_des).
  Vec3 f_des_W = Vec3::Zero();
  // m/(N*s), K_a for this command; <= 0 uses the controller's default.
  double admittance_gain = 0.0;

  // The ABI's r = 1 admittance command: f_des is the force applied along
  // n_d (normalised here; zero n_d gives pure motion control).
  static SlaveSetpoint admittance(const Vec3& p_des_WT, const Vec3& v_des_WT_W,
                                  const Vec3& n_d_W, double f_des,
                                  double admittance_gain = 0.0) noexcept;
  static SlaveSetpoint motion(const Vec3& p_des_WT,
                              const Vec3& v_des_WT_W = Vec3::Zero()) noexcept;
};

struct SlaveMeasurement {
  Vec3 p_WT = Vec3::Zero();        // m, measured_cp position
  Vec3 f_meas_T_W = Vec3::Zero();  // N, measured_cf: environment on tool, W axes
};

struct SlaveControllerParams {
  Vec3 k_rr = Vec3::Constant(10.0);    // 1/s, resolved-rates gain per W axis, >= 0
  double admittance_gain = 0.0;        // m/(N*s), default K_a, >= 0
  double force_integral_gain = 0.0;    // m/(N*s^2), K_i, >= 0
  double force_integral_limit = 0.0;   // N*s, bound on |integral(e_f)|, >= 0
  double velocity_limit = 0.01;        // m/s, bound on |v_cmd|, > 0
  double force_limit = 2.0;            // N, bound on |f_des| and on the push, > 0
  double max_following_error = 0.005;  // m, bound on |p_cmd - p_WT|, > 0

  static SlaveControllerParams scalar_rr(double k_rr) noexcept {
    SlaveControllerParams p;
    p.k_rr = Vec3::Constant(k_rr);
    return p;
  }
};

// Flags of one update (bits of SlaveControlOutput::flags).
enum : uint32_t {
  kHeld = 1u << 0,               // hold command: a non-finite input, bad dt, or kHold
  kNonFiniteInput = 1u << 1,     // the hold was caused by NaN/inf input
  kVelocityLimited = 1u << 2,    // |v| was scaled down to velocity_limit
  kForceLimited = 1u << 3,       // |Omega f_des| was scaled down to force_limit
  kOverForce = 1u << 4,          // |f_applied| > force_limit: pushing further refused
  kIntegratorFrozen = 1u << 5,   // conditional integration skipped this tick
  kIntegratorClamped = 1u << 6,  // |integral| hit force_integral_limit
  kFollowingClamped = 1u << 7,   // p_cmd pulled back to max_following_error
};

struct SlaveControlOutput {
  Vec3 v_cmd_WT_W = Vec3::Zero();  // m/s, to the LLC
  Vec3 p_cmd_WT = Vec3::Zero();    // m, integrated desired position, to the LLC
  Vec3 f_cmd_W = Vec3::Zero();     // N, Omega f_des after the force limit (Fig. 3's f_cmd_perp)
  Vec3 v_motion_W = Vec3::Zero();  // m/s, (I - Omega) v_m, before the limits (diagnostic)
  Vec3 v_force_W = Vec3::Zero();   // m/s, Omega v_f, before the limits (diagnostic)
  Vec3 e_f_W = Vec3::Zero();       // N, force error Omega (f_des - f_applied)
  int rank = 0;                    // force-controlled directions used
  uint32_t flags = 0;
};

class SlaveController {
 public:
  // [main-thread] Throws std::invalid_argument naming the bad parameter.
  explicit SlaveController(const SlaveControllerParams& params = {});
  void set_params(const SlaveControllerParams& params);
  const SlaveControllerParams& params() const noexcept { return params_; }

  // [haptic-thread] Start from the slave at rest at p_WT: p_cmd = p_WT,
  // integral zero. A non-finite p_WT leaves the controller unprimed (the
  // first finite measurement primes it). A hold freezes p_cmd (the LLC keeps
  // the slave where it was told to stay); if the slave moved meanwhile with
  // its motors off, call reset() with its measured position before the next
  // command, so resuming is bumpless.
  void reset(const Vec3& p_WT) noexcept;

  // [haptic-thread] One tick of dt seconds (the MLC's period). Never
  // returns NaN or inf: a non-finite input (setpoint, measurement, dt) or a
  // non-positive dt gives the hold command (zero velocity, p_cmd and the
  // integral unchanged, kHeld | kNonFiniteInput).
  SlaveControlOutput update(const SlaveSetpoint& setpoint, const SlaveMeasurement& measurement,
                            double dt) noexcept;

  const Vec3& force_integral_W() const noexcept { return integral_W_; }  // N*s
  const Vec3& p_cmd_WT() const noexcept { return p_cmd_WT_; }
  bool primed() const noexcept { return primed_; }

 private:
  SlaveControlOutput hold(uint32_t flags) const noexcept;

  SlaveControllerParams params_;
  Vec3 p_cmd_WT_ = Vec3::Zero();
  Vec3 integral_W_ = Vec3::Zero();
  bool primed_ = false;
};

}  // namespace vfix::control
