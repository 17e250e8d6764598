// Fails force-limit: presses the slave with 3 N, declaring max_slave_force
// 2 N.
#include "faulty_behavior.hpp"

namespace {
class FaultyPress final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_force_limit";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following that presses harder than declared.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    Follow::evaluate(in, out);
    if (out.has_slave() && out.raw().slave->mode != VFIX_CMD_NONE)
      out.slave_admittance(in.p_master_W(), in.v_master_W(), faulty::Vec3(0, 0, -1),
                           1.5 * faulty::kMaxSlaveForce);
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyPress)
