// Fails no-slave: evaluate reads the slave's reading without checking that
// there is a slave, and does not declare VFIX_BEHAVIOR_NEEDS_SLAVE: a
// null dereference in a scene without one.
#include "faulty_behavior.hpp"

namespace {
class FaultyNoSlave final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_no_slave";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following that crashes without a slave.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    if (in.slave->t_sample > in.t + 1.0) return;  // in.slave is NULL without a slave
    Follow::evaluate(in, out);
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyNoSlave)
