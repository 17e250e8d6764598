// A fixture that pulls the tool towards a point with a spring: the smallest
// useful fixture, written as a plugin author outside vfix would.
#include <vfix/sdk.hpp>

class PointSpring final : public vfix::sdk::Fixture {
 public:
  static constexpr const char* kName = "point_spring";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Pulls the tool towards a point with a spring.";
  static constexpr auto kParams = vfix::sdk::schema(
      vfix::sdk::vec3("target", "m", 0, 0, 0.01, -1, 1, "Point the tool is pulled to."),
      vfix::sdk::real("stiffness", "N/m", 100, 0, 1000, "Spring rate towards the point."));
  static constexpr uint32_t kTarget = vfix::sdk::index_of(kParams, "target");
  static constexpr uint32_t kStiffness = vfix::sdk::index_of(kParams, "stiffness");

  using Fixture::Fixture;

  uint32_t evaluate(const vfix::sdk::FixtureInput&, vfix::sdk::Elements out) override {
    if (out.empty()) return 0;
    // A frame at the target with equal gains on every axis and both sides is
    // an isotropic spring: the sign selection of Algorithm 1 changes nothing.
    vfix_vf_element e = vfix::sdk::make_element(vfix::Mat3::Identity(), params().vector(kTarget));
    const double k = params().number(kStiffness);
    for (int i = 0; i < 3; ++i) e.k_pos[i] = e.k_neg[i] = k;
    out[0] = e;
    return 1;
  }

  vfix_fixture_info info() const override {
    return vfix::sdk::fixture_info(1, 1000, 0, 0);
  }
};

VFIX_FIXTURE_PLUGIN(PointSpring)
