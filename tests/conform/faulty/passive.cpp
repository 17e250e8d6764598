// Fails passive: besides the wall, a second element whose bias is a swirl
// about the z axis near the origin, f = c w(r) (-y, x, 0) with c = 1000 N/m
// and w = 1 - r^2/R^2 inside R = 30 mm (continuous, within max_force, but
// with a curl: it does about c w 2 pi r^2 of work around a circle of
// radius r, some 20 mJ around a 2 mm one near the origin).
#include "faulty_wall.hpp"

namespace {
class FaultySwirl final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_passive";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall with a swirling (non-conservative) bias.";
  static constexpr double kCurl = 1000.0;  // N/m
  static constexpr double kRadius = 0.03;  // m
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    if (out.size() < 2) return 0;
    const uint32_t n = Wall::evaluate(in, out);
    if (n == 0) return 0;
    const faulty::Vec3& p = in.p_WT;
    const double w = std::max(0.0, 1.0 - p.squaredNorm() / (kRadius * kRadius));
    vfix_vf_element& e = out[1];
    e = faulty::sdk::make_element(vfix::Mat3::Identity(), p);
    e.a_pos[0] = e.a_neg[0] = -kCurl * w * p.y();
    e.a_pos[1] = e.a_neg[1] = kCurl * w * p.x();
    return 2;
  }
  vfix_fixture_info info() const override {
    return faulty::sdk::fixture_info(2, faulty::kMaxStiffness, faulty::kMaxDamping, 12.0);
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultySwirl)
