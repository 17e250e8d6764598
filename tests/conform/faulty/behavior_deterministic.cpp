// Fails deterministic: a static call counter (shared by every instance of
// the library) nudges the reflected force by parts in 1e9.
#include "faulty_behavior.hpp"

namespace {
unsigned calls = 0;

class FaultyCounter final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_deterministic";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following with a static call counter.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    Follow::evaluate(in, out);
    out.raw().master_f_W[0] += 1e-9 * static_cast<double>(++calls % 1021) / 1021.0;
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyCounter)
