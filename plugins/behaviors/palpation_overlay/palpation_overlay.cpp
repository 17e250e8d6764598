// palpation_overlay: telemanipulation with superimposed palpation motion
// (the paper's section 2): position following, plus a periodic indentation
// of the slave's probe along the surface normal,
//   d(t) = A (1 - cos(2 pi f t)) / 2,  0 <= d <= A,
// into the tissue. The profile starts at zero depth with zero velocity on
// entering the mode, so the overlay itself never steps the slave; the
// contact force then swings with the local stiffness, which is what
// palpation feels for (the model's palpation fixture renders the same
// stiffness on the master).
#include "common/shared_params.hpp"

#include <vfix/sdk.hpp>

#include <cmath>
#include <numbers>

namespace {

namespace sdk = vfix::sdk;
namespace bh = vfix::behaviors;
using vfix::Vec3;

class PalpationOverlay final : public sdk::Behavior {
 public:
  static constexpr const char* kName = "palpation_overlay";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "Position following with a periodic indentation along the surface normal.";
  static constexpr auto kParams = bh::concat(
      bh::concat(bh::map_params(), bh::normal_params()),
      sdk::schema(
          sdk::real("amplitude", "m", 0.001, 0, 0.01, "Peak indentation depth."),
          sdk::real("frequency", "Hz", 1, 0, 10, "Indentations per second."),
          sdk::boolean("render_fixtures", true,
                       "The master feels the scene's fixtures (the model).")));
  static constexpr uint32_t kAmplitude = sdk::index_of(kParams, "amplitude");
  static constexpr uint32_t kFrequency = sdk::index_of(kParams, "frequency");
  static constexpr uint32_t kRenderFixtures = sdk::index_of(kParams, "render_fixtures");

  explicit PalpationOverlay(const sdk::Context& ctx) : Behavior(ctx) {
    bh::load_map<PalpationOverlay>(params(), map_);
    bh::load_normal<PalpationOverlay>(host(), params(), normal_);
  }

  void enter(const sdk::BehaviorInput& in) override {
    map_.enter(in.p_master_W(), in.p_slave_W(), bh::anchor<PalpationOverlay>(params()));
    normal_.reset();
    phase_ = 0.0;
  }

  void evaluate(const sdk::BehaviorInput& in, sdk::BehaviorOutput& out) override {
    if (!params().flag(kRenderFixtures)) out.clear_master_elements();
    const bh::NormalChoice n = normal_.update(in);
    // The phase is integrated, so that a runtime change of frequency bends
    // the wave instead of jumping along it.
    const double a = params().number(kAmplitude);
    const double w = 2.0 * std::numbers::pi * params().number(kFrequency);
    const double dt = std::isfinite(in.dt) && in.dt > 0 ? in.dt : 0.0;
    phase_ = std::fmod(phase_ + w * dt, 2.0 * std::numbers::pi);
    const double depth = 0.5 * a * (1.0 - std::cos(phase_));
    const double rate = 0.5 * a * w * std::sin(phase_);
    const bool clutch =
        bh::button_pressed(in.master->buttons, bh::clutch_button<PalpationOverlay>(params()));
    const Vec3 p = map_.target(in.p_master_W(), clutch) - depth * n.n_W;
    const Vec3 v = map_.velocity(in.v_master_W()) - rate * n.n_W;
    out.slave_servo_cp(p, v);
  }

  vfix_behavior_info info() const override { return sdk::behavior_info(0, 0); }

 private:
  bh::TeleopMap map_;
  bh::SurfaceNormal normal_;
  double phase_ = 0.0;
};

}  // namespace

VFIX_BEHAVIOR_PLUGIN(PalpationOverlay)
