// Fails create-destroy: the constructor refuses a stiffness the schema
// allows (above 4000 N/m of 0..5000).
#include "faulty_wall.hpp"

namespace {
class FaultyCreate final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_create_destroy";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall whose constructor refuses in-range stiffness.";
  explicit FaultyCreate(const faulty::sdk::Context& ctx) : Wall(ctx) {
    if (params().number(faulty::kStiffness) > 4000.0)
      throw faulty::sdk::Error("stiffness above 4000 N/m is not supported");
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyCreate)
