// Fails rejects-out-of-range: its own set_param returns success for any
// value, keeping only those in range.
#include "faulty_behavior.hpp"

namespace {
class FaultyRange final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_rejects_out_of_range";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following whose set_param accepts anything.";
  using Follow::Follow;
};

int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error, size_t size) {
  static_cast<faulty::sdk::Behavior*>(self)->params().set(index, *v, error, size);  // refusal dropped
  return 0;
}

const void* get_interface(const char* id) {
  using Glue = faulty::sdk::BehaviorGlue<FaultyRange>;
  static const vfix_behavior_api api{sizeof(vfix_behavior_api), 0, &Glue::enter, &Glue::evaluate,
                                     &set_param, &Glue::get_info};
  return std::strcmp(id, VFIX_BEHAVIOR_INTERFACE) == 0 ? &api : nullptr;
}
}  // namespace

VFIX_PLUGIN_INTERFACE(FaultyRange, get_interface)
VFIX_PLUGINS(FaultyRange)
