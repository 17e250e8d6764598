// Contact point and surface normal from the slave's force sensor, the
// paper's section 3.1: the normal is the direction of the measured contact
// force through a moving average ("a moving average filter with a width of
// 30 samples obtained at a frequency of 1 kHz"), the surface frictionless
// (lubricated), so the force is along the normal; the contact point of a
// ball probe of radius r is x_cont = x_EE - n r.
//
// The position is averaged over the same window as the force, so that the
// normal and the point it is applied to describe the same instant (the
// window's middle): pairing a 30 ms-old normal with the current position
// would smear the point along the path by speed x 15 ms.
//
// Contact has hysteresis on |f|: it engages above `engage_force` and
// releases below `release_force`, so a reading hovering at one threshold
// does not toggle it every tick. A constant sensor bias (calibrated by
// calibrate_probe(), explore/probe_calibration.hpp) is subtracted first.
//
// Thread: any one thread at a time (the modeler drains the haptic tap
// through it); noexcept, no allocation (a fixed ring). Units SI, frame W.
#pragma once

#include <vfix/frames.hpp>

#include <array>
#include <cstdint>

namespace vfix::explore {

struct ContactEstimatorConfig {
  uint32_t width = 30;          // samples, 1..ContactEstimator::kMaxWidth
  // A light touch: an exploration presses 0.1-0.2 N so that the tissue
  // gives little under the probe (docs/exploration.md); the sensor's noise
  // (5 mN) averaged over 30 samples is far below these.
  double engage_force = 0.05;   // N, > 0
  double release_force = 0.025; // N, 0..engage_force
  double probe_radius = 0.003;  // m, >= 0 (the ball's; or the calibrated effective one)
  Vec3 sensor_bias = Vec3::Zero();  // N, subtracted from every reading
};

// One filtered estimate, valid when in_contact.
struct ContactEstimate {
  bool in_contact = false;
  double t = 0;                     // s, the window's middle
  Vec3 tool_W = Vec3::Zero();       // m, mean probe centre over the window
  Vec3 force_W = Vec3::Zero();      // N, mean bias-corrected reading
  Vec3 normal_W = Vec3::UnitZ();    // unit, outward surface normal
  Vec3 contact_W = Vec3::Zero();    // m, tool_W - normal_W * probe_radius
};

class ContactEstimator {
 public:
  static constexpr uint32_t kMaxWidth = 256;

  // Out-of-range fields are clamped (width to 1..kMaxWidth, release to
  // 0..engage); validate() says which one first.
  explicit ContactEstimator(const ContactEstimatorConfig& config = {}) noexcept;
  // "" or the first bad field and its range.
  static const char* validate(const ContactEstimatorConfig& config) noexcept;

  void reset() noexcept;
  // One reading: time (s), probe centre (m, W) and the force the
  // environment exerts on the probe (N, W). A non-finite reading is skipped
  // (and says so: false).
  bool add(double t, const Vec3& tool_W, const Vec3& f_meas_W) noexcept;
  // The estimate after the last reading.
  const ContactEstimate& estimate() const noexcept { return estimate_; }
  // True once the window has filled since the last reset: estimates before
  // that average fewer readings than configured.
  bool settled() const noexcept { return count_ == config_.width; }
  const ContactEstimatorConfig& config() const noexcept { return config_; }

 private:
  struct Reading {
    double t;
    Vec3 p, f;
  };
  void resum() noexcept;

  ContactEstimatorConfig config_;
  std::array<Reading, kMaxWidth> ring_{};
  Vec3 sum_p_ = Vec3::Zero(), sum_f_ = Vec3::Zero();
  double sum_t_ = 0;
  uint32_t next_ = 0, count_ = 0;
  ContactEstimate estimate_;
};

}  // namespace vfix::explore
