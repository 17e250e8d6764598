#include "model/model_api.hpp"

#include "model/model.hpp"

namespace vfix::model {

namespace {

// A handle from a plugin is trusted no further than its magic word: a
// dangling or foreign pointer is a plugin bug we cannot fully guard, but a
// null or a non-model is refused.
const Model* as_model(const vfix_model* m) noexcept {
  if (m == nullptr || m->magic != kModelMagic) return nullptr;
  return static_cast<const Model*>(m);
}

int32_t closest_surface(const vfix_model* m, const double p_W[3], vfix_query_cache* cache,
                        vfix_surface_point* out) {
  const Model* model = as_model(m);
  return model != nullptr ? model->closest_surface(p_W, cache, out) : 1;
}

int32_t closest_curve(const vfix_model* m, const double p_W[3], vfix_query_cache* cache,
                      vfix_curve_point* out) {
  const Model* model = as_model(m);
  return model != nullptr ? model->closest_curve(p_W, cache, out) : 1;
}

uint32_t kind(const vfix_model* m) {
  const Model* model = as_model(m);
  return model != nullptr ? model->kind : 0u;
}

uint64_t generation(const vfix_model* m) {
  const Model* model = as_model(m);
  return model != nullptr ? model->generation() : 0u;
}

int32_t curve_at(const vfix_model* m, double s, vfix_curve_point* out) {
  const Model* model = as_model(m);
  return model != nullptr ? model->curve_at(s, out) : 1;
}

constexpr vfix_model_api kApi{sizeof(vfix_model_api), 0, &closest_surface, &closest_curve, &kind,
                              &generation, &curve_at};

}  // namespace

const vfix_model_api* model_api() noexcept { return &kApi; }

}  // namespace vfix::model
