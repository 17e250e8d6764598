// Fails rejects-out-of-range: its own set_param (instead of the SDK's)
// returns success for any value, keeping only those in range: a host that
// trusted it would believe a stiffness of 1e9 N/m was applied.
#include "faulty_wall.hpp"

namespace {
class FaultyRange final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_rejects_out_of_range";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall whose set_param accepts out-of-range values.";
  using Wall::Wall;
};

int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error, size_t size) {
  auto* f = static_cast<faulty::sdk::Fixture*>(self);
  f->params().set(index, *v, error, size);  // the refusal is dropped
  return 0;
}

const void* get_interface(const char* id) {
  using Glue = faulty::sdk::FixtureGlue<FaultyRange>;
  static const vfix_fixture_api api{sizeof(vfix_fixture_api), 0, &Glue::evaluate, &set_param,
                                    &Glue::get_info};
  return std::strcmp(id, VFIX_FIXTURE_INTERFACE) == 0 ? &api : nullptr;
}
}  // namespace

VFIX_PLUGIN_INTERFACE(FaultyRange, get_interface)
VFIX_PLUGINS(FaultyRange)
