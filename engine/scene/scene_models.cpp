#include "scene/scene_models.hpp"

#include "explore/scan_plan.hpp"
#include "geometry/curve.hpp"
#include "geometry/curve_csv.hpp"

#include <exception>

namespace vfix {

namespace {

// A scan region's raster plan as a free curve (no normals: the force control
// finds the height). Planned here and not in the model room: planning is
// explore's, and explore sits above model (docs/architecture.md, the layers).
model::Model* load_scan_plan(model::ModelLibrary& library, const CurveSpec& c, std::string* why) {
  try {
    geometry::CurveCsvOptions co;
    co.metres_per_unit = c.source.metres_per_unit;
    const geometry::CurvePoints pts = geometry::read_curve_csv(c.source.path.string(), co);
    const double direction = c.plan.shortest
                                 ? explore::shortest_raster_angle(pts.points, c.plan.spacing)
                                 : c.plan.direction;
    const explore::ScanPlan plan = explore::plan_raster(pts.points, c.plan.spacing, direction);
    std::string add_why;
    model::Model* m =
        library.add_curve(c.name, geometry::Curve::from_polyline(plan.points), "", &add_why);
    if (m == nullptr) *why = add_why + " (from " + c.source.path.string() + ")";
    return m;
  } catch (const std::exception& e) {
    *why = "curve '" + c.name + "': " + e.what();
    return nullptr;
  }
}

}  // namespace

std::shared_ptr<SceneModels> load_models(const SceneSpec& spec, BuildError* error) {
  auto models = std::make_shared<SceneModels>();
  std::string why;
  for (const SurfaceSpec& s : spec.surfaces) {
    if (models->library.load_surface(s.name, s.source, &why) == nullptr) {
      build_failed(error, BuildError::Kind::kResource, s.origin, why);
      return nullptr;
    }
  }
  for (const CurveSpec& c : spec.curves) {
    const model::Model* m = c.plan.spacing > 0 ? load_scan_plan(models->library, c, &why)
                                               : models->library.load_curve(c.name, c.source, &why);
    if (m == nullptr) {
      build_failed(error, BuildError::Kind::kResource, c.origin, why);
      return nullptr;
    }
  }
  return models;
}

}  // namespace vfix
