#include "sim/tremor.hpp"

#include "sim/rng.hpp"

#include <cmath>
#include <numbers>

namespace vfix::sim {

Tremor::Tremor(uint64_t seed) noexcept {
  Rng rng(seed);
  for (auto& axis : phase_)
    for (double& ph : axis) ph = 2.0 * std::numbers::pi * rng.uniform();
}

void Tremor::evaluate(double tau, double rms, double centre_hz, Vec3& d_W,
                      Vec3& v_W) const noexcept {
  d_W.setZero();
  v_W.setZero();
  if (!(rms > 0.0) || !(centre_hz > 0.0)) return;
  const double amplitude = rms * std::sqrt(2.0 / kComponents);
  for (int i = 0; i < kComponents; ++i) {
    const double w = 2.0 * std::numbers::pi * centre_hz * kSpread[i];
    for (int a = 0; a < 3; ++a) {
      const double arg = w * tau + phase_[a][i];
      d_W[a] += amplitude * std::sin(arg);
      v_W[a] += amplitude * w * std::cos(arg);
    }
  }
}

}  // namespace vfix::sim
