// press_zone: a spring towards a point, within a radius of it. The kind of
// fixture a new user writes from docs/plugin-guide.md (issue 21), built
// twice: with VFIX_TEST_INERT_OUTSIDE it returns an element with every gain
// zero outside its region (the mistake: composed priority(zone, on_surface)
// it wins every tick and surface following never renders), without it it
// returns no element there (the fix).
#include <vfix/sdk.hpp>

namespace sdk = vfix::sdk;

class PressZone final : public sdk::Fixture {
 public:
  static constexpr const char* kName = "press_zone";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A spring towards a point, within a radius of it.";
  static constexpr double kMaxStiffness = 1000.0;  // N/m
  static constexpr auto kParams = sdk::schema(
      sdk::vec3("centre", "m", 0, 0, 0, -1, 1, "The point the tool is pulled to."),
      sdk::real("radius", "m", 0.005, 0, 0.1, "How far from the centre the spring acts."),
      sdk::real("stiffness", "N/m", 200, 0, kMaxStiffness, "The spring, on every axis."));
  static constexpr uint32_t kCentre = sdk::index_of(kParams, "centre");
  static constexpr uint32_t kRadius = sdk::index_of(kParams, "radius");
  static constexpr uint32_t kStiffness = sdk::index_of(kParams, "stiffness");

  using Fixture::Fixture;

  // [haptic-thread]
  uint32_t evaluate(const sdk::FixtureInput& in, sdk::Elements out) override {
    if (out.empty() || !in.p_WT.allFinite()) return 0;
    const vfix::Vec3 centre = params().vector(kCentre);
    vfix_vf_element& el = out[0];
    el = sdk::make_element(vfix::Mat3::Identity(), centre);  // every gain zero
    if ((in.p_WT - centre).norm() > params().number(kRadius)) {
#ifdef VFIX_TEST_INERT_OUTSIDE
      return 1;  // the mistake: "nothing to do" as an inert element
#else
      return 0;  // does not apply here: no element
#endif
    }
    const double k = params().number(kStiffness);
    for (int a = 0; a < 3; ++a) el.k_pos[a] = el.k_neg[a] = k;
    return 1;
  }

  // [thread-safe]
  vfix_fixture_info info() const override {
    return sdk::fixture_info(1, kMaxStiffness, 0.0, 0.0, VFIX_FIXTURE_FLAG_ENGAGES);
  }
};

VFIX_FIXTURE_PLUGIN(PressZone)
