#include "model/model_library.hpp"

#include "core/names.hpp"
#include "core/units.hpp"
#include "geometry/bernstein.hpp"
#include "geometry/curve_csv.hpp"
#include "geometry/curve_projection.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/smoothing_spline.hpp"

#include <charconv>
#include <exception>

namespace vfix::model {

namespace {

bool fail(std::string* error, std::string text) {
  if (error != nullptr) *error = std::move(text);
  return false;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A length unit ("mm", "m", "cm", "in"...) to metres.
bool length_unit(std::string_view text, double& metres, std::string* error) {
  units::ParseError e;
  const std::optional<units::Unit> u = units::parse(text, e);
  if (!u) return fail(error, "unit '" + std::string(text) + "': " + e.message);
  if (!(u->dim == units::Dimension{1, 0, 0, 0}))
    return fail(error, "unit '" + std::string(text) + "' is not a length (expected m, cm or mm)");
  metres = u->scale;
  return true;
}

// "name=path,key=value,...": the name, the path and the options in order.
struct Spec {
  std::string name;
  std::string path;
  std::vector<std::pair<std::string, std::string>> options;
};

std::optional<Spec> split_spec(std::string_view spec, std::string_view what, std::string* error) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string_view::npos) {
    fail(error, std::string(what) + " '" + std::string(spec) +
                    "': expected NAME=FILE[,key=value...]");
    return std::nullopt;
  }
  Spec s;
  s.name = std::string(trim(spec.substr(0, eq)));
  std::string_view rest = spec.substr(eq + 1);
  const std::size_t comma = rest.find(',');
  s.path = std::string(trim(rest.substr(0, comma)));
  if (s.path.empty()) {
    fail(error, std::string(what) + " '" + std::string(spec) + "': no file after '='");
    return std::nullopt;
  }
  rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
  while (!rest.empty()) {
    const std::size_t next = rest.find(',');
    const std::string_view item = trim(rest.substr(0, next));
    rest = next == std::string_view::npos ? std::string_view() : rest.substr(next + 1);
    const std::size_t ieq = item.find('=');
    if (ieq == std::string_view::npos) {
      fail(error, std::string(what) + " '" + s.name + "': option '" + std::string(item) +
                      "' is not key=value");
      return std::nullopt;
    }
    s.options.emplace_back(std::string(trim(item.substr(0, ieq))),
                           std::string(trim(item.substr(ieq + 1))));
  }
  return s;
}

}  // namespace

std::optional<std::pair<std::string, SurfaceSource>> parse_surface_spec(std::string_view spec,
                                                                        std::string* error) {
  std::optional<Spec> s = split_spec(spec, "--model", error);
  if (!s) return std::nullopt;
  SurfaceSource src;
  src.path = s->path;
  for (const auto& [key, value] : s->options) {
    if (key == "units") {
      if (!length_unit(value, src.metres_per_unit, error)) return std::nullopt;
      src.units_name = value;
    } else if (key == "backend") {
      if (!parse_backend(value, src.backend)) {
        fail(error, "--model '" + s->name + "': backend '" + value +
                        "' is unknown (expected vfix, embree or cgal)");
        return std::nullopt;
      }
    } else {
      fail(error, "--model '" + s->name + "': option '" + key +
                      "' is unknown (expected units or backend)");
      return std::nullopt;
    }
  }
  return std::make_pair(s->name, src);
}

std::optional<std::pair<std::string, CurveSource>> parse_curve_spec(std::string_view spec,
                                                                    std::string* error) {
  std::optional<Spec> s = split_spec(spec, "--curve", error);
  if (!s) return std::nullopt;
  CurveSource src;
  src.path = s->path;
  for (const auto& [key, value] : s->options) {
    if (key == "units") {
      if (!length_unit(value, src.metres_per_unit, error)) return std::nullopt;
    } else if (key == "fit") {
      if (value == "spline") {
        src.fit = CurveFit::kSpline;
      } else if (value == "bernstein") {
        src.fit = CurveFit::kBernstein;
      } else if (value == "polyline") {
        src.fit = CurveFit::kPolyline;
      } else {
        fail(error, "--curve '" + s->name + "': fit '" + value +
                        "' is unknown (expected spline, bernstein or polyline)");
        return std::nullopt;
      }
    } else if (key == "order") {
      int order = 0;
      const auto r = std::from_chars(value.data(), value.data() + value.size(), order);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size() || order < 1 || order > 30) {
        fail(error, "--curve '" + s->name + "': order '" + value +
                        "' is not a whole number from 1 to 30");
        return std::nullopt;
      }
      src.bernstein_order = order;
    } else if (key == "on") {
      src.on_surface = value;
    } else {
      fail(error, "--curve '" + s->name + "': option '" + key +
                      "' is unknown (expected units, fit, order or on)");
      return std::nullopt;
    }
  }
  return std::make_pair(s->name, src);
}

bool ModelLibrary::check_name(const std::string& name, std::string* error) const {
  if (!is_snake_case(name))
    return fail(error, "model name '" + name + "' is not snake_case (expected e.g. 'phantom')");
  if (models_.count(name) != 0) return fail(error, "model '" + name + "' is defined twice");
  return true;
}

Model* ModelLibrary::add_surface(const std::string& name, const geometry::TriangleMesh& mesh,
                                 SurfaceBackend backend, std::string* error) {
  if (!check_name(name, error)) return nullptr;
  try {
    auto m = std::make_unique<Model>(name, build_surface(mesh, backend));
    Model* raw = m.get();
    models_.emplace(name, std::move(m));
    return raw;
  } catch (const std::exception& e) {
    fail(error, "model '" + name + "': " + e.what());
    return nullptr;
  }
}

Model* ModelLibrary::load_surface(const std::string& name, const SurfaceSource& source,
                                  std::string* error) {
  if (!check_name(name, error)) return nullptr;
  geometry::LoadOptions lo;
  lo.metres_per_unit = source.metres_per_unit;
  lo.units_name = source.units_name;
  lo.units_given = true;
  geometry::MeshLoadError le;
  std::optional<geometry::LoadedMesh> loaded = geometry::load_mesh(source.path, lo, &le);
  if (!loaded) {
    fail(error, "model '" + name + "': " + le.text());
    return nullptr;
  }
  std::string why;
  Model* m = add_surface(name, loaded->mesh, source.backend, &why);
  if (m == nullptr) fail(error, why + " (from " + source.path.string() + ")");
  return m;
}

Model* ModelLibrary::add_curve(const std::string& name, geometry::Curve curve,
                               const std::string& on_surface, std::string* error) {
  if (!check_name(name, error)) return nullptr;
  const SurfaceSnapshot* surface = nullptr;
  if (!on_surface.empty()) {
    const Model* s = find(on_surface);
    if (s == nullptr || s->model_kind() != VFIX_MODEL_SURFACE) {
      fail(error, "curve '" + name + "': on='" + on_surface + "' names no surface model");
      return nullptr;
    }
    surface = s->surface_now();
  }
  try {
    if (surface != nullptr) {
      // On the surface exactly: the fit leaves it by its residual.
      curve = geometry::project_curve_onto_mesh(curve, *surface->query).curve;
    }
    auto m = std::make_unique<Model>(name, build_curve(std::move(curve), surface));
    Model* raw = m.get();
    models_.emplace(name, std::move(m));
    return raw;
  } catch (const std::exception& e) {
    fail(error, "curve '" + name + "': " + e.what());
    return nullptr;
  }
}

Model* ModelLibrary::load_curve(const std::string& name, const CurveSource& source,
                                std::string* error) {
  if (!check_name(name, error)) return nullptr;
  try {
    geometry::CurveCsvOptions co;
    co.metres_per_unit = source.metres_per_unit;
    const geometry::CurvePoints pts = geometry::read_curve_csv(source.path.string(), co);
    geometry::Curve curve;
    switch (source.fit) {
      case CurveFit::kPolyline:
        curve = geometry::Curve::from_polyline(pts.points);
        break;
      case CurveFit::kSpline:
        curve = geometry::fit_smoothing_spline(pts.points).curve;
        break;
      case CurveFit::kBernstein:
        curve = geometry::fit_bernstein(pts.points, source.bernstein_order).curve;
        break;
    }
    std::string why;
    Model* m = add_curve(name, std::move(curve), source.on_surface, &why);
    if (m == nullptr) fail(error, why + " (from " + source.path.string() + ")");
    return m;
  } catch (const std::exception& e) {
    fail(error, "curve '" + name + "': " + e.what());
    return nullptr;
  }
}

Model* ModelLibrary::find(std::string_view name) const noexcept {
  const auto it = models_.find(name);
  return it == models_.end() ? nullptr : it->second.get();
}

std::vector<const Model*> ModelLibrary::models() const {
  std::vector<const Model*> out;
  for (const auto& [name, m] : models_) out.push_back(m.get());
  return out;
}

std::size_t ModelLibrary::reclaim() noexcept {
  std::size_t n = 0;
  for (auto& [name, m] : models_) n += m->reclaim();
  return n;
}

}  // namespace vfix::model
