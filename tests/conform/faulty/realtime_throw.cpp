// Fails realtime-evaluate: evaluate uses an exception for control flow and
// catches it itself, so the output stays right and only the throw (and the
// exception object's allocation) gives it away.
#include "faulty_wall.hpp"

namespace {
int (*volatile depth_of)(double) = [](double z) -> int {
  if (z < 0) throw 1;
  return 0;
};

class FaultyThrow final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_realtime_throw";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall that throws and catches in evaluate.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    try {
      depth_of(in.p_WT.z() - 1e9);  // always below: always throws
    } catch (int) {
    }
    return Wall::evaluate(in, out);
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyThrow)
