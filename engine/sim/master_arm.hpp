// The master arm under the operator's hand: a gravity-compensated point
// mass with viscous damping, pushed by the commanded force and by the hand.
// Thread: haptic (no allocation after construction).
#pragma once

#include "sim/hand.hpp"

#include <vfix/frames.hpp>

#include <cstdint>

namespace vfix::sim {

struct MasterArmParams {
  double mass = 1.0;       // kg
  double damping = 0.0;    // N*s/m, the arm's own viscous friction
  double max_force = 0.0;  // N, the actuators' limit on the commanded force
  HandParams hand;
};

class MasterArm {
 public:
  explicit MasterArm(uint64_t seed) noexcept : hand_(seed) {}

  // Time zero: the operator grasps the handle where the hand is, at rest.
  void start(const MasterArmParams& p) noexcept;

  // Advance to time tau_end with f_cmd_T_W held (zero-order hold, as a
  // real amplifier holds the last command), in substeps of at most 0.1 ms.
  // A tau_end in the past leaves the arm as it is.
  void advance_to(double tau_end, const Vec3& f_cmd_T_W, const MasterArmParams& p) noexcept;

  // The commanded force as the actuators deliver it: saturated in norm to
  // max_force, and zero if it is not finite.
  static Vec3 delivered_force(const Vec3& f_cmd_T_W, double max_force) noexcept;

  double tau() const noexcept { return tau_; }
  const Vec3& p_WT() const noexcept { return p_WT_; }
  const Vec3& v_WT_W() const noexcept { return v_WT_W_; }
  // Force the hand exerts on the handle now (what measured_cf reports).
  Vec3 hand_force_W(const MasterArmParams& p) const noexcept;
  // Where the hand is now (as of the last start or advance).
  const TargetSample& hand_pose() const noexcept { return hand_now_; }

 private:
  Hand hand_;
  double tau_ = 0.0;
  Vec3 p_WT_ = Vec3::Zero();
  Vec3 v_WT_W_ = Vec3::Zero();
  TargetSample hand_now_{Vec3::Zero(), Vec3::Zero()};  // at tau_, kept to not evaluate twice
};

}  // namespace vfix::sim
