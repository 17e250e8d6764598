// One library, three plugins of two kinds, through the SDK's factory
// (VFIX_PLUGINS): two fixtures and a behaviour.
#include <vfix/sdk.hpp>

namespace {

using vfix::sdk::real;

class MultiFloor final : public vfix::sdk::Fixture {
 public:
  static constexpr const char* kName = "multi_floor";
  static constexpr const char* kVersion = "2.0.0";
  static constexpr const char* kDescription = "A plane at z = 0 (first of three in one library).";
  static constexpr auto kParams = vfix::sdk::schema(
      real("stiffness", "N/m", 400, 0, 5000, "Spring out of the plane."));
  using Fixture::Fixture;
  uint32_t evaluate(const vfix::sdk::FixtureInput& in, vfix::sdk::Elements out) override {
    if (out.empty() || in.p_WT.z() >= 0.0) return 0;
    out[0] = vfix::sdk::make_element(vfix::Mat3::Identity(), vfix::Vec3(in.p_WT.x(), in.p_WT.y(), 0));
    out[0].k_neg[2] = params().number(0);
    return 1;
  }
  vfix_fixture_info info() const override {
    return vfix::sdk::fixture_info(1, params().number(0), 0.0, 0.0);
  }
};

class MultiCeiling final : public vfix::sdk::Fixture {
 public:
  static constexpr const char* kName = "multi_ceiling";
  static constexpr const char* kVersion = "2.0.0";
  static constexpr const char* kDescription = "A plane at z = height pushing down.";
  static constexpr auto kParams = vfix::sdk::schema(
      real("stiffness", "N/m", 300, 0, 5000, "Spring out of the plane."),
      real("height", "m", 0.1, -1, 1, "Height of the plane.", 0));
  using Fixture::Fixture;
  uint32_t evaluate(const vfix::sdk::FixtureInput& in, vfix::sdk::Elements out) override {
    const double h = params().number(1);
    if (out.empty() || in.p_WT.z() <= h) return 0;
    out[0] = vfix::sdk::make_element(vfix::Mat3::Identity(), vfix::Vec3(in.p_WT.x(), in.p_WT.y(), h));
    out[0].k_pos[2] = params().number(0);
    return 1;
  }
  vfix_fixture_info info() const override {
    return vfix::sdk::fixture_info(1, params().number(0), 0.0, 0.0);
  }
};

class MultiHold final : public vfix::sdk::Behavior {
 public:
  static constexpr const char* kName = "multi_hold";
  static constexpr const char* kVersion = "2.0.0";
  static constexpr const char* kDescription = "Feel the fixtures; the slave holds.";
  static constexpr auto kParams = vfix::sdk::schema();
  using Behavior::Behavior;
  void evaluate(const vfix::sdk::BehaviorInput&, vfix::sdk::BehaviorOutput& out) override {
    out.slave_hold();
  }
  vfix_behavior_info info() const override { return vfix::sdk::behavior_info(0.0, 0.0); }
};

}  // namespace

VFIX_PLUGINS(MultiFloor, MultiCeiling, MultiHold)
