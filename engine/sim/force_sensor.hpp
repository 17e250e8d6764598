// A force/torque sensor's force channels: the true force plus a constant
// bias plus white Gaussian noise, one independent sample per axis per
// reading. Seeded, allocation-free.
#pragma once

#include "sim/rng.hpp"

#include <vfix/frames.hpp>

#include <cstdint>

namespace vfix::sim {

class ForceSensor {
 public:
  explicit ForceSensor(uint64_t seed) noexcept : rng_(seed) {}

  // Draw the noise of the next reading (N, per axis standard deviation
  // noise_std). Kept until the next draw, so that the controller that uses
  // the sensor between two readings sees the same reading the host does.
  void draw(double noise_std) noexcept {
    for (int a = 0; a < 3; ++a) noise_[a] = noise_std > 0.0 ? noise_std * rng_.gaussian() : 0.0;
  }

  Vec3 reading(const Vec3& f_true_W, const Vec3& bias_W) const noexcept {
    return f_true_W + bias_W + noise_;
  }

 private:
  Rng rng_;
  Vec3 noise_ = Vec3::Zero();
};

}  // namespace vfix::sim
