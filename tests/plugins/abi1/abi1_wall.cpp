// Built against the frozen ABI 1.4 headers (include/vfix, as vfix 1.4
// shipped them): an ABI 1 fixture, which vfix 2 must keep loading through
// its adapter. A plane at z = 0 with a spring.
#include <vfix/sdk.hpp>

namespace {

class Abi1Wall final : public vfix::sdk::Fixture {
 public:
  static constexpr const char* kName = "abi1_wall";
  static constexpr const char* kVersion = "1.4.0";
  static constexpr const char* kDescription = "A plane at z = 0, built against ABI 1.4.";
  static constexpr auto kParams = vfix::sdk::schema(
      vfix::sdk::real("stiffness", "N/m", 500, 0, 5000, "Spring out of the plane."));
  static constexpr uint32_t kStiffness = vfix::sdk::index_of(kParams, "stiffness");
  using Fixture::Fixture;

  uint32_t evaluate(const vfix::sdk::FixtureInput& in, vfix::sdk::Elements out) override {
    if (out.empty() || in.p_WT.z() >= 0.0) return 0;
    vfix_vf_element e = vfix::sdk::make_element(vfix::Mat3::Identity(),
                                                vfix::Vec3(in.p_WT.x(), in.p_WT.y(), 0.0));
    e.k_neg[2] = params().number(kStiffness);
    out[0] = e;
    return 1;
  }
  vfix_fixture_info info() const override {
    return vfix::sdk::fixture_info(1, params().number(kStiffness), 0.0, 0.0);
  }
};

}  // namespace

VFIX_FIXTURE_PLUGIN(Abi1Wall)
