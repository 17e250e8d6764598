// The master-to-slave position map of telemanipulation:
//   p_slave_des = offset + scale * p_master
// (master, slave and model frames registered to W, the paper's section 2.3),
// with a clutch: while it is held the slave's target stays put and the
// master moves freely; on release the offset is re-anchored so that the
// target continues from where it stopped (no jump).
//
// Thread: haptic; noexcept, no allocation.
#pragma once

#include <vfix/frames.hpp>

namespace vfix::behaviors {

class TeleopMap {
 public:
  void configure(double scale, const Vec3& offset_W) noexcept {
    scale_ = scale;
    offset_ = offset_W;
    base_offset_ = offset_W;
  }
  // On enter(): the configured offset, or (anchor) the offset that maps
  // the master's position onto the slave's, so the slave starts where it is.
  void enter(const Vec3& p_master_W, const Vec3& p_slave_W, bool anchor) noexcept {
    offset_ = anchor ? Vec3(p_slave_W - scale_ * p_master_W) : base_offset_;
    clutched_ = false;
    held_ = offset_ + scale_ * p_master_W;
  }
  // The slave's target this tick.
  Vec3 target(const Vec3& p_master_W, bool clutch) noexcept {
    if (clutch) {
      clutched_ = true;
      return held_;
    }
    if (clutched_) {
      offset_ = held_ - scale_ * p_master_W;
      clutched_ = false;
    }
    held_ = offset_ + scale_ * p_master_W;
    return held_;
  }
  Vec3 velocity(const Vec3& v_master_W) const noexcept {
    return clutched_ ? Vec3(Vec3::Zero()) : Vec3(scale_ * v_master_W);
  }
  bool clutched() const noexcept { return clutched_; }

 private:
  double scale_ = 1.0;
  Vec3 offset_ = Vec3::Zero(), base_offset_ = Vec3::Zero(), held_ = Vec3::Zero();
  bool clutched_ = false;
};

// True when `button` (0..31) is pressed in the device's button bits; a
// negative button is "no clutch".
inline bool button_pressed(uint32_t buttons, int button) noexcept {
  return button >= 0 && button < 32 && ((buttons >> button) & 1u) != 0;
}

}  // namespace vfix::behaviors
