#include "explore/contact_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace vfix::explore {

namespace {
ContactEstimatorConfig clamped(ContactEstimatorConfig c) noexcept {
  c.width = std::clamp<uint32_t>(c.width, 1, ContactEstimator::kMaxWidth);
  if (!(std::isfinite(c.engage_force) && c.engage_force > 0)) c.engage_force = 0.2;
  c.release_force = std::isfinite(c.release_force)
                        ? std::clamp(c.release_force, 0.0, c.engage_force)
                        : 0.5 * c.engage_force;
  if (!(std::isfinite(c.probe_radius) && c.probe_radius >= 0)) c.probe_radius = 0;
  if (!c.sensor_bias.allFinite()) c.sensor_bias.setZero();
  return c;
}
}  // namespace

const char* ContactEstimator::validate(const ContactEstimatorConfig& c) noexcept {
  if (c.width < 1 || c.width > kMaxWidth) return "width must be 1..256 samples";
  if (!(std::isfinite(c.engage_force) && c.engage_force > 0))
    return "engage_force must be a finite force > 0 N";
  if (!(std::isfinite(c.release_force) && c.release_force >= 0 &&
        c.release_force <= c.engage_force))
    return "release_force must be 0..engage_force";
  if (!(std::isfinite(c.probe_radius) && c.probe_radius >= 0))
    return "probe_radius must be a finite length >= 0 m";
  if (!c.sensor_bias.allFinite()) return "sensor_bias must be finite";
  return "";
}

ContactEstimator::ContactEstimator(const ContactEstimatorConfig& config) noexcept
    : config_(clamped(config)) {}

void ContactEstimator::reset() noexcept {
  sum_p_.setZero();
  sum_f_.setZero();
  sum_t_ = 0;
  next_ = count_ = 0;
  estimate_ = ContactEstimate{};
}

void ContactEstimator::resum() noexcept {
  sum_p_.setZero();
  sum_f_.setZero();
  sum_t_ = 0;
  for (uint32_t i = 0; i < count_; ++i) {
    sum_p_ += ring_[i].p;
    sum_f_ += ring_[i].f;
    sum_t_ += ring_[i].t;
  }
}

bool ContactEstimator::add(double t, const Vec3& tool_W, const Vec3& f_meas_W) noexcept {
  if (!std::isfinite(t) || !tool_W.allFinite() || !f_meas_W.allFinite()) return false;
  const Reading r{t, tool_W, f_meas_W - config_.sensor_bias};
  if (count_ == config_.width) {
    const Reading& old = ring_[next_];
    sum_p_ -= old.p;
    sum_f_ -= old.f;
    sum_t_ -= old.t;
  } else {
    ++count_;
  }
  ring_[next_] = r;
  sum_p_ += r.p;
  sum_f_ += r.f;
  sum_t_ += r.t;
  next_ = (next_ + 1) % config_.width;
  // Running sums drift by rounding (and t grows): recompute once per lap.
  if (next_ == 0) resum();

  const double inv = 1.0 / static_cast<double>(count_);
  ContactEstimate& e = estimate_;
  e.t = sum_t_ * inv;
  e.tool_W = sum_p_ * inv;
  e.force_W = sum_f_ * inv;
  const double m = e.force_W.norm();
  e.in_contact = e.in_contact ? m >= config_.release_force : m > config_.engage_force;
  if (m > 0) e.normal_W = e.force_W / m;
  e.contact_W = e.tool_W - e.normal_W * config_.probe_radius;
  return true;
}

}  // namespace vfix::explore
