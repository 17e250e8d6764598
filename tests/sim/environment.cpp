#include "environment.hpp"

#include "geometry/shape_generators.hpp"
#include "model/model_library.hpp"
#include "plugin/host.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

namespace vfix::simtest {

namespace {
[[noreturn]] void die(const std::string& what) {
  ADD_FAILURE() << what;
  std::fprintf(stderr, "environment: %s\n", what.c_str());
  std::abort();
}
}  // namespace

struct World::Impl {
  model::ModelLibrary models;
  plugin::Host host;
};

World::World() : impl_(std::make_unique<Impl>()) { impl_->host.set_models(&impl_->models); }
World::~World() = default;

const vfix_host* World::host() const { return impl_->host.c_host(); }

World& World::add_slab(const std::string& name, double top_z, double k_left, double k_right) {
  // The unit cube [-1, 1]^3 with 8 x 8 quads a face (x = 0 is a grid line,
  // so the two regions meet along it), scaled to the slab.
  geometry::TriangleMesh m = geometry::make_cube(1.0, 8);
  const std::size_t n = m.vertices.size();
  std::vector<bool> top(n);
  for (std::size_t i = 0; i < n; ++i) {
    geometry::Vec3& v = m.vertices[i];
    top[i] = v.z() == 1.0;
    v = geometry::Vec3(0.1 * v.x(), 0.1 * v.y(), top_z - 0.01 + 0.01 * v.z());
  }
  m.triangle_stiffness.assign(m.triangles.size(), kNoAnnotation);
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    if (!(top[t[0]] && top[t[1]] && top[t[2]])) continue;
    const double cx = (m.vertices[t[0]].x() + m.vertices[t[1]].x() + m.vertices[t[2]].x()) / 3.0;
    m.triangle_stiffness[f] = cx < 0.0 ? k_left : k_right;
  }
  std::string error;
  if (impl_->models.add_surface(name, m, model::SurfaceBackend::kVfix, &error) == nullptr)
    die("add_surface " + name + ": " + error);
  return *this;
}

World& World::load_mm(const std::string& name, const std::filesystem::path& path) {
  model::SurfaceSource src;
  src.path = path;
  src.metres_per_unit = 1e-3;
  src.units_name = "mm";
  std::string error;
  if (impl_->models.load_surface(name, src, &error) == nullptr)
    die("load_surface " + name + ": " + error);
  return *this;
}

std::filesystem::path deformed_phantom_path() {
  return std::filesystem::path(VFIX_ASSETS_DIR) / "phantom-deformed.ply";
}

}  // namespace vfix::simtest
