// Built against the frozen ABI 1.4 headers: an ABI 1 behaviour that keeps
// the fixtures and holds the slave.
#include <vfix/sdk.hpp>

namespace {

class Abi1Hold final : public vfix::sdk::Behavior {
 public:
  static constexpr const char* kName = "abi1_hold";
  static constexpr const char* kVersion = "1.4.0";
  static constexpr const char* kDescription = "Feel the fixtures, the slave holds (ABI 1.4).";
  static constexpr auto kParams = vfix::sdk::schema(
      vfix::sdk::real("bias", "N", 0, 0, 2, "A force along +z added to the master's."));
  static constexpr uint32_t kBias = vfix::sdk::index_of(kParams, "bias");
  using Behavior::Behavior;

  void evaluate(const vfix::sdk::BehaviorInput&, vfix::sdk::BehaviorOutput& out) override {
    out.set_master_force(vfix::Vec3(0, 0, params().number(kBias)));
    out.slave_hold();
  }
  vfix_behavior_info info() const override { return vfix::sdk::behavior_info(2.0, 0.0); }
};

}  // namespace

VFIX_BEHAVIOR_PLUGIN(Abi1Hold)
