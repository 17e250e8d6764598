// model_mediated: model-mediated telemanipulation (the paper's sections 2
// and 2.1, [5]): the operator feels the model's fixtures on the master; the
// slave follows the master's position in hybrid motion/force control, with
// the force along the estimated surface normal regulated to a set value
// (the paper's experiments: 0.7 N). Motion is commanded across the normal,
// force along it, so a model that is off by a few millimetres does not make
// the slave lose contact or dig in (the reason for hybrid control in [6, 7]).
#include "common/shared_params.hpp"

#include <vfix/sdk.hpp>

namespace {

namespace sdk = vfix::sdk;
namespace bh = vfix::behaviors;

class ModelMediated final : public sdk::Behavior {
 public:
  static constexpr const char* kName = "model_mediated";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "The master feels the model; the slave follows in hybrid motion/force control.";
  static constexpr double kMaxForce = 5.0;  // N
  static constexpr auto kParams = bh::concat(
      bh::concat(bh::map_params(), bh::normal_params()),
      sdk::schema(
          sdk::real("force", "N", 0.7, 0, kMaxForce,
                    "Force the slave's probe applies along the surface normal."),
          sdk::real("admittance_gain", "m/(N*s)", 0, 0, 0.1,
                    "Velocity per newton of force error (0: the slave's own).")));
  static constexpr uint32_t kForce = sdk::index_of(kParams, "force");
  static constexpr uint32_t kGain = sdk::index_of(kParams, "admittance_gain");

  explicit ModelMediated(const sdk::Context& ctx) : Behavior(ctx) {
    bh::load_map<ModelMediated>(params(), map_);
    bh::load_normal<ModelMediated>(host(), params(), normal_);
  }

  void enter(const sdk::BehaviorInput& in) override {
    map_.enter(in.p_master_W(), in.p_slave_W(), bh::anchor<ModelMediated>(params()));
    normal_.reset();
  }

  void evaluate(const sdk::BehaviorInput& in, sdk::BehaviorOutput& out) override {
    // The master keeps the preloaded fixtures: the operator feels the model.
    const bh::NormalChoice n = normal_.update(in);
    const bool clutch =
        bh::button_pressed(in.master->buttons, bh::clutch_button<ModelMediated>(params()));
    const vfix::Vec3 p = map_.target(in.p_master_W(), clutch);
    // The probe pushes into the surface: along minus the outward normal.
    out.slave_admittance(p, map_.velocity(in.v_master_W()), -n.n_W, params().number(kForce),
                         params().number(kGain));
  }

  vfix_behavior_info info() const override {
    return sdk::behavior_info(0, kMaxForce, 0, 0, 0, VFIX_BEHAVIOR_NEEDS_SLAVE);
  }

 private:
  bh::TeleopMap map_;
  bh::SurfaceNormal normal_;
};

}  // namespace

VFIX_BEHAVIOR_PLUGIN(ModelMediated)
