// The plugin guide's behaviour example (docs/plugin-guide.md, section 11b),
// verbatim: built and run by tests/integration so the guide cannot rot.
#include <vfix/sdk.hpp>

class PressDown final : public vfix::sdk::Behavior {
 public:
  static constexpr const char* kName = "press_down";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following with a downward push.";
  static constexpr auto kParams = vfix::sdk::schema(
      vfix::sdk::real("push", "N", 0.5, 0, 2, "Force on the hand, down."));
  static constexpr uint32_t kPush = vfix::sdk::index_of(kParams, "push");
  using Behavior::Behavior;

  // [haptic thread] Once, when the mode becomes active: capture what it starts from.
  void enter(const vfix::sdk::BehaviorInput&) override {}

  // [haptic thread] Every tick: no allocation, lock, blocking call or throw.
  void evaluate(const vfix::sdk::BehaviorInput& in, vfix::sdk::BehaviorOutput& out) override {
    // out.master_elements() already holds the scene's fixtures at the master's
    // tool: keep them (the operator feels the model), clear_master_elements(),
    // or add_master_element(...).
    out.set_master_force(vfix::Vec3(0, 0, -params().number(kPush)));
    out.slave_servo_cp(in.p_master_W(), in.v_master_W());
    // or: out.slave_admittance(x_des, v_des, n_d, f_des) for hybrid motion/force.
  }

  // [any thread] The bounds the engine and `vfix conform` hold it to.
  vfix_behavior_info info() const override {
    return vfix::sdk::behavior_info(/*max_master_force=*/2.0, /*max_slave_force=*/0.0);
  }
};
VFIX_BEHAVIOR_PLUGIN(PressDown)
