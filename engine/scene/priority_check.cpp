#include "scene/priority_check.hpp"

#include <algorithm>
#include <limits>

#include "model/model.hpp"

namespace vfix {

bool model_bounds(const model::ModelLibrary& models, Vec3& lo, Vec3& hi) {
  bool any = false;
  Vec3 l = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 h = -l;
  auto take = [&](const std::vector<Vec3>& points) {
    for (const Vec3& p : points) {
      if (!p.allFinite()) continue;
      l = l.cwiseMin(p);
      h = h.cwiseMax(p);
      any = true;
    }
  };
  for (const model::Model* m : models.models()) {
    if (const model::SurfaceSnapshot* s = m->surface_now(); s != nullptr && s->mesh)
      take(s->mesh->vertices());
    if (const model::CurveSnapshot* c = m->curve_now(); c != nullptr) take(c->curve.vertices());
  }
  if (!any) return false;
  lo = l;
  hi = h;
  return true;
}

std::vector<render::PriorityProbeFinding> probe_scene_priorities(
    render::Composition& fixtures, const model::ModelLibrary& models, uint32_t max_elements) {
  Vec3 lo = Vec3::Ones(), hi = Vec3::Zero();  // lo > hi: "no models" to the probe
  model_bounds(models, lo, hi);
  render::PriorityProbeOptions o;
  o.max_elements = std::max<uint32_t>(1, max_elements);
  return render::probe_priorities(fixtures, lo, hi, o);
}

}  // namespace vfix
