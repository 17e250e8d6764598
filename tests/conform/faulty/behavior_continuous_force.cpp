// Fails continuous: the extra master force reverses (+-2.7 N along x, max
// 3 N) every 100 ms, a buzz within force-limit's bound.
#include <cmath>

#include "faulty_behavior.hpp"

namespace {
class FaultyBuzz final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_continuous_force";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following whose master force reverses.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    Follow::evaluate(in, out);
    const bool odd = static_cast<long long>(std::floor(in.t / 0.1)) % 2 != 0;
    out.set_master_force(faulty::Vec3(odd ? 2.7 : -2.7, 0, 0));
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyBuzz)
