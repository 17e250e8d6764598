#include "sim/master_arm.hpp"

#include "sim/substeps.hpp"

#include <cmath>

namespace vfix::sim {

void MasterArm::start(const MasterArmParams& p) noexcept {
  tau_ = 0.0;
  hand_now_ = hand_.pose_at(p.hand, 0.0);
  p_WT_ = hand_now_.p_W;
  v_WT_W_.setZero();
}

Vec3 MasterArm::delivered_force(const Vec3& f_cmd_T_W, double max_force) noexcept {
  if (!f_cmd_T_W.allFinite() || !(max_force > 0.0)) return Vec3::Zero();
  const double n = f_cmd_T_W.norm();
  return n > max_force ? Vec3(f_cmd_T_W * (max_force / n)) : f_cmd_T_W;
}

void MasterArm::advance_to(double tau_end, const Vec3& f_cmd_T_W,
                           const MasterArmParams& p) noexcept {
  const SubstepPlan plan = plan_substeps(tau_end - tau_);
  if (plan.count == 0 || !(p.mass > 0.0)) return;
  // The last substep lands on tau_end exactly, whatever the rounding of
  // count * dt, so time never drifts from the caller's clock.
  const double tau_first = tau_ + plan.skipped;
  const Vec3 f_act = delivered_force(f_cmd_T_W, p.max_force);
  const double m = p.mass;
  // Both dampers (the arm's and the hand's) are linear in v: treated
  // implicitly they are stable for any gain, and the springs (hand) with
  // semi-implicit Euler are stable for omega*dt < 2 (here < 0.1).
  const double c = p.damping + p.hand.damping;
  for (int i = 0; i < plan.count; ++i) {
    tau_ = (i + 1 == plan.count) ? tau_end : tau_first + (i + 1) * plan.dt;
    hand_now_ = hand_.pose_at(p.hand, tau_);
    const Vec3 f_explicit =
        p.hand.stiffness * (hand_now_.p_W - p_WT_) + p.hand.damping * hand_now_.v_W + f_act;
    v_WT_W_ = (v_WT_W_ + (plan.dt / m) * f_explicit) / (1.0 + plan.dt * c / m);
    p_WT_ += plan.dt * v_WT_W_;
  }
}

Vec3 MasterArm::hand_force_W(const MasterArmParams& p) const noexcept {
  return Hand::force_on_handle(p.hand, hand_now_, p_WT_, v_WT_W_);
}

}  // namespace vfix::sim
