// Fails param-thread-safety: its own set_param stores the offset one
// component at a time, 100 us apart, so evaluate can command a target with
// a new x and an old y and z. Each component is atomic: the fault is the
// torn vector, not a data race.
#include <atomic>
#include <chrono>
#include <thread>

#include "faulty_behavior.hpp"

namespace {
class FaultyTorn final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_param_thread_safety";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following whose offset updates tear.";
  explicit FaultyTorn(const faulty::sdk::Context& ctx) : Follow(ctx) {
    for (int k = 0; k < 3; ++k) offset_[k].store(ctx.values[faulty::kOffset].vec[k]);
  }
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    Follow::evaluate(in, out);
    if (!out.has_slave() || out.raw().slave->mode == VFIX_CMD_NONE) return;
    const faulty::Vec3 offset(offset_[0].load(std::memory_order_relaxed),
                              offset_[1].load(std::memory_order_relaxed),
                              offset_[2].load(std::memory_order_relaxed));
    vfix::store(faulty::Vec3(in.p_master_W() + offset), out.raw().slave->p_des_WT);
  }
  void store_offset(const double* v) {
    for (int k = 0; k < 3; ++k) {
      offset_[k].store(v[k], std::memory_order_relaxed);
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }

 private:
  std::atomic<double> offset_[3];
};

int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error, size_t size) {
  auto* b = static_cast<FaultyTorn*>(static_cast<faulty::sdk::Behavior*>(self));
  if (!b->params().set(index, *v, error, size)) return 1;  // range checks as the SDK's
  if (index == faulty::kOffset) b->store_offset(v->vec);
  return 0;
}

const void* get_interface(const char* id) {
  using Glue = faulty::sdk::BehaviorGlue<FaultyTorn>;
  static const vfix_behavior_api api{sizeof(vfix_behavior_api), 0, &Glue::enter, &Glue::evaluate,
                                     &set_param, &Glue::get_info};
  return std::strcmp(id, VFIX_BEHAVIOR_INTERFACE) == 0 ? &api : nullptr;
}
}  // namespace

VFIX_PLUGIN_INTERFACE(FaultyTorn, get_interface)
VFIX_PLUGINS(FaultyTorn)
