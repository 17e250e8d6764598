// Fails finite-output: the wall without its finite-input guard, so a NaN
// position becomes a NaN frame origin.
#include "faulty_wall.hpp"

namespace {
class FaultyFinite final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_finite_output";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall that passes NaN input through.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    if (out.empty()) return 0;
    return faulty::wall_element(params(), in.p_WT, params().vector(faulty::kNormal), out[0]) ? 1 : 0;
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyFinite)
