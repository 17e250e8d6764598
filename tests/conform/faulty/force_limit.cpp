// Fails force-limit: a constant 1 N bias along the normal (continuous and
// conservative) while get_info declares max_force 0.5 N.
#include "faulty_wall.hpp"

namespace {
class FaultyForce final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_force_limit";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall whose bias exceeds its declared max_force.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    const uint32_t n = Wall::evaluate(in, out);
    if (n == 1) out[0].a_pos[2] = out[0].a_neg[2] = 1.0;
    return n;
  }
  vfix_fixture_info info() const override {
    return faulty::sdk::fixture_info(1, faulty::kMaxStiffness, faulty::kMaxDamping, 0.5);
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyForce)
