// Not faulty: the base behaviour as it is, which `vfix conform` must pass
// entirely (passive SKIPs: not a behaviour check).
#include "faulty_behavior.hpp"

namespace {
class GoodBehavior final : public faulty::Follow {
 public:
  static constexpr const char* kName = "good_behavior";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following with force reflection.";
  using Follow::Follow;
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(GoodBehavior)
