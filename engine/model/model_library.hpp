// The scene's named models: what MODEL and CURVE parameters name, and what
// vfix_host.find_model resolves. Loading reads files (mesh: mesh_io, curve:
// CSV), converts units once, and builds the query structures.
//
// Threads: [main-thread] for everything but find(), which is [thread-safe]
// once loading is over (the map is not changed while plugins run).
#pragma once

#include "model/model.hpp"

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vfix::model {

struct SurfaceSource {
  std::filesystem::path path;
  double metres_per_unit = 1e-3;  // files are in millimetres unless told
  std::string units_name = "mm";
  SurfaceBackend backend = SurfaceBackend::kVfix;
};

// How a curve CSV becomes the curve fixtures follow.
enum class CurveFit {
  kPolyline,  // the points as given
  kSpline,    // cubic smoothing spline, smoothing chosen by GCV
  kBernstein  // Bernstein polynomial of `bernstein_order` (the paper's 10)
};

struct CurveSource {
  std::filesystem::path path;
  double metres_per_unit = 1e-3;
  CurveFit fit = CurveFit::kSpline;
  int bernstein_order = 10;
  // A surface model already in the library: the curve is projected onto it
  // and carries its normals. Empty: a free curve (no normals).
  std::string on_surface;
  // A scan region's raster plan is not a fit of this room's: the scene plans
  // it (explore/scan_plan.hpp, above this room) and adds it by add_curve.
};

class ModelLibrary {
 public:
  ModelLibrary() = default;
  ModelLibrary(const ModelLibrary&) = delete;
  ModelLibrary& operator=(const ModelLibrary&) = delete;

  // Each returns the model, or null with a message naming the file (and
  // line or byte), the model and what was expected. A name must be
  // snake_case and new.
  Model* add_surface(const std::string& name, const geometry::TriangleMesh& mesh,
                     SurfaceBackend backend, std::string* error);
  Model* load_surface(const std::string& name, const SurfaceSource& source, std::string* error);
  Model* add_curve(const std::string& name, geometry::Curve curve, const std::string& on_surface,
                   std::string* error);
  Model* load_curve(const std::string& name, const CurveSource& source, std::string* error);

  // [thread-safe] null when there is no model of that name.
  Model* find(std::string_view name) const noexcept;
  std::vector<const Model*> models() const;
  bool empty() const noexcept { return models_.empty(); }

  // [main-thread] Free replaced snapshots no query still reads.
  std::size_t reclaim() noexcept;

 private:
  bool check_name(const std::string& name, std::string* error) const;
  std::map<std::string, std::unique_ptr<Model>, std::less<>> models_;
};

// "name=path[,units=mm][,backend=vfix]" (a CLI --model) or
// "name=path[,units=mm][,fit=spline|bernstein|polyline][,order=10][,on=surface]"
// (--curve): parsed into name and source, or nullopt with the reason.
std::optional<std::pair<std::string, SurfaceSource>> parse_surface_spec(std::string_view spec,
                                                                        std::string* error);
std::optional<std::pair<std::string, CurveSource>> parse_curve_spec(std::string_view spec,
                                                                    std::string* error);

}  // namespace vfix::model
