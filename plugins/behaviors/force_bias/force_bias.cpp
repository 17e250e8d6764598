// force_bias: telemanipulation with force bias (the paper's section 2 lists
// it among the behaviour modes): position following, and a bias force on the
// master's tool that the operator feels, constant in W or along the surface
// normal (pressing the hand towards the tissue helps keep a steady contact
// while tracing, as surface following's bias a- does in Algorithm 1). The
// normal comes from the slave's contact force, else the model at the slave's
// probe, else the approach direction.
#include "common/shared_params.hpp"

#include <vfix/sdk.hpp>

#include <cmath>

namespace {

namespace sdk = vfix::sdk;
namespace bh = vfix::behaviors;
using vfix::Vec3;

class ForceBias final : public sdk::Behavior {
 public:
  static constexpr const char* kName = "force_bias";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Position following with a bias force on the master, constant or along the normal.";
  static constexpr double kMaxBias = 3.0;  // N, per component and along the normal
  static constexpr auto kParams = bh::concat(
      bh::concat(bh::map_params(), bh::normal_params()),
      sdk::schema(
          sdk::vec3("bias", "N", 0, 0, 0, -kMaxBias, kMaxBias,
                    "Constant force on the master's tool (W)."),
          sdk::real("normal_bias", "N", 0.5, -kMaxBias, kMaxBias,
                    "Force on the master's tool into the surface, along the normal."),
          sdk::boolean("render_fixtures", true,
                       "The master feels the scene's fixtures (the model).")));
  static constexpr uint32_t kBias = sdk::index_of(kParams, "bias");
  static constexpr uint32_t kNormalBias = sdk::index_of(kParams, "normal_bias");
  static constexpr uint32_t kRenderFixtures = sdk::index_of(kParams, "render_fixtures");

  explicit ForceBias(const sdk::Context& ctx) : Behavior(ctx) {
    bh::load_map<ForceBias>(params(), map_);
    bh::load_normal<ForceBias>(host(), params(), normal_);
  }

  void enter(const sdk::BehaviorInput& in) override {
    map_.enter(in.p_master_W(), in.p_slave_W(), bh::anchor<ForceBias>(params()));
    normal_.reset();
  }

  void evaluate(const sdk::BehaviorInput& in, sdk::BehaviorOutput& out) override {
    if (!params().flag(kRenderFixtures)) out.clear_master_elements();
    const bh::NormalChoice n = normal_.update(in);
    out.set_master_force(params().vector(kBias) - params().number(kNormalBias) * n.n_W);
    const bool clutch =
        bh::button_pressed(in.master->buttons, bh::clutch_button<ForceBias>(params()));
    out.slave_servo_cp(map_.target(in.p_master_W(), clutch), map_.velocity(in.v_master_W()));
  }

  vfix_behavior_info info() const override {
    // |bias| <= sqrt(3) kMaxBias, plus |normal_bias| along a unit normal.
    return sdk::behavior_info(std::sqrt(3.0) * kMaxBias + kMaxBias, 0);
  }

 private:
  bh::TeleopMap map_;
  bh::SurfaceNormal normal_;
};

}  // namespace

VFIX_BEHAVIOR_PLUGIN(ForceBias)
