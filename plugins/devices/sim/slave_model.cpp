#include "sim/slave_model.hpp"

#include "sim/substeps.hpp"

namespace vfix::simdev {

void SlaveModel::start(const Vec3& p_WT) noexcept {
  tau_ = 0.0;
  stage_.reset(p_WT);
}

void SlaveModel::advance_to(double tau_end, const SlaveCommand& cmd, bool motors_on,
                            const SlaveModelParams& p) noexcept {
  const SubstepPlan plan = plan_substeps(tau_end - tau_);
  if (plan.count == 0) return;
  for (int i = 0; i < plan.count; ++i) {
    const ContactState c = contact(p);
    const Vec3 v_cmd =
        motors_on ? mlc_velocity(cmd, stage_.p_WT(), sensor_.reading(c.f_W, p.sensor_bias_W),
                                 p.mlc)
                  : Vec3::Zero();
    stage_.step(plan.dt, v_cmd, c.f_W, motors_on, p.stage);
  }
  tau_ = tau_end;
}

}  // namespace vfix::simdev
