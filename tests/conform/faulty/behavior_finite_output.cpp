// Fails finite-output: above a 4 N slave reading it commands ADMITTANCE
// with f_des NaN (a force law divided by its own saturation margin).
#include <limits>

#include "faulty_behavior.hpp"

namespace {
class FaultyNaN final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_finite_output";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following with a NaN f_des in hard contact.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    Follow::evaluate(in, out);
    if (out.has_slave() && out.raw().slave->mode != VFIX_CMD_NONE && in.f_slave_W().norm() > 4.0)
      out.slave_admittance(in.p_master_W(), in.v_master_W(), faulty::Vec3(0, 0, -1),
                           std::numeric_limits<double>::quiet_NaN());
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyNaN)
