// Contact and surface-normal estimation from the slave's force sensor, the
// paper's section 3.1: "n = f_s / |f_s| ... obtained through a moving average
// filter with a width of 30 samples obtained at a frequency of 1 kHz",
// frictionless contact assumed (a lubricated surface), so the measured force
// is along the surface normal.
//
// Contact has hysteresis (engage above `engage_force`, release below
// `release_force`) so that a reading hovering at the threshold does not
// toggle the force-control direction every tick.
//
// Thread: haptic; noexcept, no allocation (a fixed ring).
#pragma once

#include <vfix/frames.hpp>

#include <array>
#include <cstdint>

namespace vfix::behaviors {

class ContactNormal {
 public:
  static constexpr uint32_t kMaxWidth = 256;

  // width in samples (1..kMaxWidth), forces in N, release <= engage.
  void configure(uint32_t width, double engage_force, double release_force) noexcept;
  void reset() noexcept;

  // One sensor reading: measured_cf, the force the environment exerts on
  // the tool (N, W). Non-finite readings are skipped.
  void add(const Vec3& f_meas_W) noexcept;

  bool in_contact() const noexcept { return contact_; }
  // The moving average of the readings (N, W).
  Vec3 mean_force() const noexcept;
  // Outward surface normal at the contact (unit, W): the mean reading's
  // direction; valid when in_contact().
  Vec3 normal() const noexcept;

 private:
  std::array<Vec3, kMaxWidth> ring_{};
  Vec3 sum_ = Vec3::Zero();
  uint32_t width_ = 30, next_ = 0, count_ = 0;
  double engage_ = 0.2, release_ = 0.1;
  bool contact_ = false;
};

// Where a behaviour takes the surface normal from, best first: the contact
// force (when in contact), the model's normal at the slave's probe (when
// the behaviour binds a model), else a fixed approach direction. Returns
// the outward normal (unit, W): the probe pushes along -normal.
struct NormalChoice {
  Vec3 n_W = Vec3::UnitZ();
  enum Source : uint32_t { kContact, kModel, kApproach } source = kApproach;
};

}  // namespace vfix::behaviors
