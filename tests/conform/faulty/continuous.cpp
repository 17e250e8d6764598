// Fails continuous: a 1 N push out of the wall only while inside, so the
// force steps by 1 N at the plane; declared within max_force, conservative
// (its potential is continuous), but without VFIX_FIXTURE_FLAG_ENGAGES.
#include "faulty_wall.hpp"

namespace {
class FaultyStep final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_continuous";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall whose force steps at the plane.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    const uint32_t n = Wall::evaluate(in, out);
    if (n == 1) out[0].a_neg[2] = 1.0;
    return n;
  }
  vfix_fixture_info info() const override {
    return faulty::sdk::fixture_info(1, faulty::kMaxStiffness, faulty::kMaxDamping, 1.0);
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyStep)
