// position_following: the slave follows the master's position (scaled,
// offset, clutched), the paper's "simple position following
// telemanipulation" (section 2). The master renders the scene's fixtures
// unless told not to.
#include "common/shared_params.hpp"

#include <vfix/sdk.hpp>

namespace {

namespace sdk = vfix::sdk;
namespace bh = vfix::behaviors;

class PositionFollowing final : public sdk::Behavior {
 public:
  static constexpr const char* kName = "position_following";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "The slave follows the master's position, scaled and offset, with a clutch.";
  static constexpr auto kParams = bh::concat(
      bh::map_params(),
      sdk::schema(sdk::boolean("render_fixtures", true,
                               "The master feels the scene's fixtures (the model).")));
  static constexpr uint32_t kRenderFixtures = sdk::index_of(kParams, "render_fixtures");

  explicit PositionFollowing(const sdk::Context& ctx) : Behavior(ctx) {
    bh::load_map<PositionFollowing>(params(), map_);
  }

  void enter(const sdk::BehaviorInput& in) override {
    map_.enter(in.p_master_W(), in.p_slave_W(), bh::anchor<PositionFollowing>(params()));
  }

  void evaluate(const sdk::BehaviorInput& in, sdk::BehaviorOutput& out) override {
    if (!params().flag(kRenderFixtures)) out.clear_master_elements();
    const bool clutch =
        bh::button_pressed(in.master->buttons, bh::clutch_button<PositionFollowing>(params()));
    const vfix::Vec3 p = map_.target(in.p_master_W(), clutch);
    out.slave_servo_cp(p, map_.velocity(in.v_master_W()));
  }

  vfix_behavior_info info() const override { return sdk::behavior_info(0, 0); }

 private:
  bh::TeleopMap map_;
};

}  // namespace

VFIX_BEHAVIOR_PLUGIN(PositionFollowing)
