// Not a check of its own: the runner's. Dereferences null for a non-finite
// position, so finite-output's child dies of SIGSEGV and the suite must
// report "crashed" and go on.
#include "faulty_wall.hpp"

namespace {
int* volatile nowhere = nullptr;

class FaultyCrash final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_crash";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall that crashes on a non-finite position.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    if (!in.p_WT.allFinite()) *nowhere = 1;
    return Wall::evaluate(in, out);
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyCrash)
