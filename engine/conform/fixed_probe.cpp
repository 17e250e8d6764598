#include "conform/fixed_probe.hpp"

namespace vfix::conform {

FixedProbe::FixedProbe(const Context& c, const Instance& f)
    : f_(f),
      behavior_(f.behavior() != nullptr),
      elements_(f.fixture() != nullptr ? element_capacity(f.info()) : 1) {
  if (behavior_)
    rig_ = std::make_unique<BehaviorRig>(f.behavior_info(), c.ref.workspace.origin_probe);
}

void FixedProbe::at(const Vec3& p, std::string& out) {
  out.clear();
  if (behavior_) {
    BehaviorSample s;
    s.p_m = p;
    s.p_s = p + Vec3(0, 0, -0.5e-3);
    s.f_s = Vec3(0.6, 0, 1.9);
    const bool enter = !entered_ || p != entered_at_;
    rig_->tick(f_, s, enter);
    entered_ = true;
    entered_at_ = p;
    out = rig_->bytes();
  } else if (f_.fixture() != nullptr) {
    elements_.evaluate(f_, make_input(0, p, Vec3::Zero()));
    out.append(reinterpret_cast<const char*>(&elements_.n), sizeof elements_.n);
    out.append(reinterpret_cast<const char*>(elements_.data.data()),
               sizeof(vfix_vf_element) * elements_.n);
  }
}

}  // namespace vfix::conform
