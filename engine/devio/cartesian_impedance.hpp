// The dVRK's Cartesian impedance (cisst prmCartesianImpedance) and the law
// sawControllers' osaCartesianImpedanceController applies with it inside the
// arm's loop. The dvrk_mtm plugin predicts with it the force the arm will
// apply; the MTM emulator applies it; a test holds it equal to vfix's own
// Algorithm 1 under the element mapping below.
//
// Thread: any. Everything is noexcept and allocation-free.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>

#include <cstdint>

namespace vfix::devio {

// prmCartesianImpedanceHalfPlaneGains: per axis of the force frame.
struct HalfPlaneGains {
  double P[3] = {0, 0, 0};         // N/m (negative pulls back)
  double D[3] = {0, 0, 0};         // N*s/m (negative damps)
  double Bias[3] = {0, 0, 0};      // N
  double Deadband[3] = {0, 0, 0};  // m (the controller uses |Deadband|)
};

// prmCartesianImpedance, every field (the streamer keeps a field left out
// of a datagram at its old value, so a sender always sends all of them).
struct CartesianImpedance {
  double ForceOrientation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};   // R_F, row-major, in base axes
  double ForcePosition[3] = {0, 0, 0};                         // m, in base axes
  double TorqueOrientation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // R_T, row-major
  HalfPlaneGains PositionPositive, PositionNegative;
  HalfPlaneGains OrientationPositive, OrientationNegative;
};

bool operator==(const CartesianImpedance& a, const CartesianImpedance& b) noexcept;

// All gains and biases zero: the arm applies no force (what vfix sends on
// stop, error and watchdog; the dVRK keeps the last impedance forever).
CartesianImpedance zero_impedance() noexcept;

// vfix's element as the dVRK's impedance: ForceOrientation = R_WC,
// ForcePosition = p_WC, P = -k, D = -b, Bias = a, Deadband = deadband, no
// orientation gains (vfix elements are translational).
CartesianImpedance impedance_from_element(const vfix_vf_element& e) noexcept;

// A constant force f_W (base axes) whatever the pose: identity frame, P = D
// = 0, Bias+ = Bias- = f. The force stream over servo_ci.
CartesianImpedance constant_force(const Vec3& f_W) noexcept;

// Every number finite.
bool impedance_finite(const CartesianImpedance& ci) noexcept;

// The force part of osaCartesianImpedanceController::Update in base axes:
// e = R_F^T (p - ForcePosition), v_F = R_F^T v; per axis the Positive half
// when e_i > 0 (e_i reduced by |DB+_i|, not below 0), else the Negative one
// (e_i raised by |DB-_i|, not above 0), F_i = P_i e_i + D_i v_i + Bias_i;
// F = R_F F. Zero for a non-finite input or result.
Vec3 impedance_force(const CartesianImpedance& ci, const Vec3& p_W, const Vec3& v_W) noexcept;

// What a master's command becomes on the dVRK (the dvrk_mtm plugin's
// policy, here so that it is tested without a socket).
enum class CiKind : uint8_t {
  kZero,    // all zero: VFIX_CMD_NONE, or a command refused
  kExact,   // the one element itself: the arm renders it at 1.5 kHz
  kStream,  // a constant force (f_T_W saturated), replaced at each update
};
struct CiChoice {
  CartesianImpedance ci;
  CiKind kind = CiKind::kZero;
  bool fallback = false;   // SERVO_CI that could not go out as the element
  bool refused = false;    // a mode the MTM does not take, or a non-finite command
  double predicted = 0.0;  // N, |force| the arm applies at (p_W, v_W)
};
// SERVO_CI with VFIX_CI_EXACT, one element, finite, whose force at the
// last measured state stays within headroom * max_force: kExact. Any other
// SERVO_CI, and SERVO_CF: kStream of f_T_W saturated in norm to max_force.
// NONE: kZero. Other modes and non-finite forces: kZero, refused.
CiChoice choose_impedance(const vfix_device_command& cmd, const Vec3& p_W, const Vec3& v_W,
                          double max_force, double headroom) noexcept;

}  // namespace vfix::devio
