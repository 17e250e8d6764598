// Physiological tremor of the operator's hand: a narrow band of sinusoids
// around a centre frequency, with phases drawn from a seed. Closed form in
// time, like the trajectory, so it needs no state while running.
#pragma once

#include <vfix/frames.hpp>

#include <cstdint>

namespace vfix::sim {

class Tremor {
 public:
  // Sinusoids per axis, at centre * kSpread[i]: four spread over +-15 %
  // give the 8-12 Hz band of physiological tremor around 10 Hz without
  // the beat of two close lines dominating.
  static constexpr int kComponents = 4;
  static constexpr double kSpread[kComponents] = {0.85, 0.95, 1.05, 1.15};

  explicit Tremor(uint64_t seed) noexcept;

  // Displacement (m) and velocity (m/s) at time tau. `rms` is the RMS
  // displacement of each axis over a long time (each sinusoid's amplitude
  // is rms * sqrt(2 / kComponents)); `centre_hz` the band's centre.
  void evaluate(double tau, double rms, double centre_hz, Vec3& d_W, Vec3& v_W) const noexcept;

 private:
  double phase_[3][kComponents];
};

}  // namespace vfix::sim
