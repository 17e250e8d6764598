// Fails create-destroy: the constructor refuses a coupling over 400 N/m
// (range 0..500).
#include <stdexcept>

#include "faulty_behavior.hpp"

namespace {
class FaultyCreate final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_create_destroy";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following that refuses a stiff coupling.";
  explicit FaultyCreate(const faulty::sdk::Context& ctx) : Follow(ctx) {
    if (ctx.values[faulty::kCoupling].number > 400)
      throw std::invalid_argument("coupling over 400 N/m is not supported");
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyCreate)
