// Not faulty: a behaviour that reads the slave's state without checking
// for it, and says so with VFIX_BEHAVIOR_NEEDS_SLAVE, so no-slave SKIPs and
// every other check passes.
#include "faulty_behavior.hpp"

namespace {
class NeedsSlave final : public faulty::Follow {
 public:
  static constexpr const char* kName = "good_behavior_needs_slave";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following that needs a slave.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    if (in.slave->t_sample > in.t + 1.0) return;  // dereferences the slave unconditionally
    Follow::evaluate(in, out);
  }
  vfix_behavior_info info() const override {
    vfix_behavior_info i = Follow::info();
    i.flags |= VFIX_BEHAVIOR_NEEDS_SLAVE;
    return i;
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(NeedsSlave)
