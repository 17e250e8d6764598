// Fails param-thread-safety: its own set_param stores the normal one
// component at a time, sleeping 100 us between the writes (as a plugin
// copying a vector field by field, preempted half-way, would), so evaluate can read
// a new x with an old y and z. Each component is atomic on its own: the
// fault is the torn vector, not a data race.
#include <atomic>
#include <chrono>
#include <thread>

#include "faulty_wall.hpp"

namespace {
class FaultyTorn final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_param_thread_safety";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall whose normal updates tear.";
  explicit FaultyTorn(const faulty::sdk::Context& ctx) : Wall(ctx) {
    for (int k = 0; k < 3; ++k) normal_[k].store(ctx.values[faulty::kNormal].vec[k]);
  }
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    if (out.empty() || !in.p_WT.allFinite()) return 0;
    const faulty::Vec3 n(normal_[0].load(std::memory_order_relaxed), normal_[1].load(std::memory_order_relaxed),
                         normal_[2].load(std::memory_order_relaxed));
    return faulty::wall_element(params(), in.p_WT, n, out[0]) ? 1 : 0;
  }
  void store_normal(const double* v) {
    for (int k = 0; k < 3; ++k) {
      normal_[k].store(v[k], std::memory_order_relaxed);
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }

 private:
  std::atomic<double> normal_[3];
};

int32_t set_param(void* self, uint32_t index, const vfix_param_value* v, char* error, size_t size) {
  auto* f = static_cast<FaultyTorn*>(static_cast<faulty::sdk::Fixture*>(self));
  if (!f->params().set(index, *v, error, size)) return 1;  // range checks as the SDK's
  if (index == faulty::kNormal) f->store_normal(v->vec);
  return 0;
}

const void* get_interface(const char* id) {
  using Glue = faulty::sdk::FixtureGlue<FaultyTorn>;
  static const vfix_fixture_api api{sizeof(vfix_fixture_api), 0, &Glue::evaluate, &set_param,
                                    &Glue::get_info};
  return std::strcmp(id, VFIX_FIXTURE_INTERFACE) == 0 ? &api : nullptr;
}
}  // namespace

VFIX_PLUGIN_INTERFACE(FaultyTorn, get_interface)
VFIX_PLUGINS(FaultyTorn)
