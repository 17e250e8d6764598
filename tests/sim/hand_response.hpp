// The linear response of the simulated master to its hand, worked out on
// paper, so that the closed-loop tests compare against physics rather
// than against the simulator's own output.
//
// Arm: m x'' = k_h (x_h - x) + b_h (x_h' - x') - b x' + f.
// From hand position to handle position: H(s) = (b_h s + k_h) / (m s^2 + (b_h + b) s + k_h).
#pragma once

#include <cmath>
#include <complex>
#include <numbers>

namespace vfix::simtest {

struct ArmConstants {
  double mass, damping, hand_stiffness, hand_damping;
};

inline double hand_to_handle_gain(const ArmConstants& a, double hz) {
  const std::complex<double> s(0.0, 2.0 * std::numbers::pi * hz);
  const std::complex<double> h = (a.hand_damping * s + a.hand_stiffness) /
                                 (a.mass * s * s + (a.hand_damping + a.damping) * s +
                                  a.hand_stiffness);
  return std::abs(h);
}

// Tremor spread as in sim/tremor.hpp (copied, not included: the test
// restates the model it checks).
inline constexpr double kTremorSpread[4] = {0.85, 0.95, 1.05, 1.15};

// Worst case of the handle's tremor on one axis: every line at its peak.
inline double tremor_peak_bound(const ArmConstants& a, double rms, double centre_hz) {
  const double amplitude = rms * std::sqrt(2.0 / 4.0);
  double sum = 0.0;
  for (double k : kTremorSpread) sum += hand_to_handle_gain(a, centre_hz * k) * amplitude;
  return sum;
}

// RMS of the handle's tremor on one axis (lines at distinct frequencies).
inline double tremor_rms(const ArmConstants& a, double rms, double centre_hz) {
  const double amplitude = rms * std::sqrt(2.0 / 4.0);
  double ms = 0.0;
  for (double k : kTremorSpread) {
    const double g = hand_to_handle_gain(a, centre_hz * k) * amplitude;
    ms += 0.5 * g * g;
  }
  return std::sqrt(ms);
}

// Decay rate (1/s) of the arm's slowest mode, for settling-time bounds.
inline double decay_rate(const ArmConstants& a, double extra_stiffness = 0.0,
                         double extra_damping = 0.0) {
  const double c = a.hand_damping + a.damping + extra_damping;
  const double k = a.hand_stiffness + extra_stiffness;
  const double disc = c * c - 4.0 * a.mass * k;
  if (disc >= 0.0) return (c - std::sqrt(disc)) / (2.0 * a.mass);  // overdamped: slow root
  return c / (2.0 * a.mass);
}

}  // namespace vfix::simtest
