// Fails continuous: the slave's target jumps 10 mm sideways and back every
// 100 ms (a raster that steps instead of moving), within every bound of
// force-limit.
#include <cmath>

#include "faulty_behavior.hpp"

namespace {
class FaultyJump final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_continuous";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following whose target steps.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    Follow::evaluate(in, out);
    if (out.has_slave() && out.raw().slave->mode != VFIX_CMD_NONE &&
        static_cast<long long>(std::floor(in.t / 0.1)) % 2 != 0)
      out.raw().slave->p_des_WT[0] += 0.01;
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyJump)
