// Fails realtime-evaluate: enter (on the haptic thread too) allocates the
// record of where the mode started; evaluate is clean.
#include <memory>

#include "faulty_behavior.hpp"

namespace {
class FaultyEnter final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_realtime_enter";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following that allocates in enter.";
  using Follow::Follow;
  void enter(const faulty::sdk::BehaviorInput& in) override {
    start_ = std::make_unique<faulty::Vec3>(in.p_master_W());
  }

 private:
  std::unique_ptr<faulty::Vec3> start_;
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyEnter)
