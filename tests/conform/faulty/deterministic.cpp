// Fails deterministic: the stiffness drifts with the host clock by parts
// in 1e9, too little to feel or to break any bound, enough to make two runs
// of the same motion differ.
#include "faulty_wall.hpp"

namespace {
class FaultyDeterministic final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_deterministic";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall whose stiffness depends on the wall clock.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    const uint32_t n = Wall::evaluate(in, out);
    const double now = host()->now(host());
    if (n == 1) out[0].k_neg[2] *= 1.0 - 1e-9 * std::fmod(now * 1e7, 1.0);
    return n;
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyDeterministic)
