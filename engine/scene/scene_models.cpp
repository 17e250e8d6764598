#include "scene/scene_models.hpp"

namespace vfix {

std::shared_ptr<SceneModels> load_models(const SceneSpec& spec, BuildError* error) {
  auto models = std::make_shared<SceneModels>();
  std::string why;
  for (const SurfaceSpec& s : spec.surfaces) {
    if (models->library.load_surface(s.name, s.source, &why) == nullptr) {
      build_failed(error, BuildError::Kind::kResource, at_origin(s.origin, why));
      return nullptr;
    }
  }
  for (const CurveSpec& c : spec.curves) {
    if (models->library.load_curve(c.name, c.source, &why) == nullptr) {
      build_failed(error, BuildError::Kind::kResource, at_origin(c.origin, why));
      return nullptr;
    }
  }
  return models;
}

}  // namespace vfix
