#include "common/contact_normal.hpp"

#include <algorithm>
#include <cmath>

namespace vfix::behaviors {

void ContactNormal::configure(uint32_t width, double engage_force,
                              double release_force) noexcept {
  width_ = std::clamp<uint32_t>(width, 1, kMaxWidth);
  engage_ = std::isfinite(engage_force) && engage_force > 0 ? engage_force : 0.2;
  release_ = std::isfinite(release_force) ? std::clamp(release_force, 0.0, engage_) : 0.5 * engage_;
  reset();
}

void ContactNormal::reset() noexcept {
  sum_.setZero();
  next_ = 0;
  count_ = 0;
  contact_ = false;
}

void ContactNormal::add(const Vec3& f) noexcept {
  if (!f.allFinite()) return;
  if (count_ == width_) {
    sum_ -= ring_[next_];
  } else {
    ++count_;
  }
  ring_[next_] = f;
  sum_ += f;
  next_ = (next_ + 1) % width_;
  // A running sum drifts by rounding: recompute it once per lap.
  if (next_ == 0) {
    sum_.setZero();
    for (uint32_t i = 0; i < count_; ++i) sum_ += ring_[i];
  }
  const double m = mean_force().norm();
  contact_ = contact_ ? m >= release_ : m > engage_;
}

Vec3 ContactNormal::mean_force() const noexcept {
  return count_ > 0 ? Vec3(sum_ / static_cast<double>(count_)) : Vec3(Vec3::Zero());
}

Vec3 ContactNormal::normal() const noexcept {
  const Vec3 m = mean_force();
  const double n = m.norm();
  return n > 0 ? Vec3(m / n) : Vec3(Vec3::UnitZ());
}

}  // namespace vfix::behaviors
