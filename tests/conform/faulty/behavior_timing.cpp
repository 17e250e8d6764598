// Fails timing (under --strict; WARNs at level 1): every 20th evaluate
// spins for 200 us.
#include <chrono>

#include "faulty_behavior.hpp"

namespace {
class FaultySlow final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_timing";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following that sometimes spins 200 us.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    if (++calls_ % 20 == 0) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      while (std::chrono::steady_clock::now() < end) {
      }
    }
    Follow::evaluate(in, out);
  }

 private:
  uint64_t calls_ = 0;
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultySlow)
