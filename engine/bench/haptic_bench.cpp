#include "bench/haptic_bench.hpp"

#include "geometry/large_mesh_generator.hpp"
#include "loop/haptic_loop.hpp"
#include "model/model_library.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "scene/teleop_scene.hpp"

#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace vfix::bench {

namespace {

using geometry::Vec3;
using plugin::DeviceInstance;
using plugin::FixtureInstance;
using plugin::ParamSet;

const plugin::PluginEntry& need(const plugin::Registry& reg, vfix_kind kind,
                                const std::string& name) {
  const plugin::PluginEntry* e = reg.find(kind, name);
  if (e == nullptr) throw std::runtime_error("vfix bench needs the plugin '" + name + "'");
  return *e;
}

void set(ParamSet& p, const std::string& assignment) {
  std::string error;
  // Written with units, as a user's --set must be.
  if (!p.parse_assignment(assignment, &error, plugin::BareNumber::kRefuse))
    throw std::runtime_error("vfix bench: " + error);
}

// The scene every size shares, scaled to the generated sphere: a bumpy
// ball of radius 30 mm, the tool stroking over its top across a curve.
struct Layout {
  double top_z;  // m, surface height at the pole
};

Layout layout(const geometry::LargeMeshSpec& spec) {
  return Layout{geometry::large_mesh_radius(spec, Vec3::UnitZ())};
}

// An arc over the pole, wavy sideways, as a target path on the surface.
geometry::Curve top_curve(const geometry::LargeMeshSpec& spec) {
  std::vector<Vec3> pts;
  constexpr int kPoints = 400;
  for (int i = 0; i < kPoints; ++i) {
    const double u = -0.45 + 0.9 * i / (kPoints - 1);
    const Vec3 d = Vec3(std::sin(u), 0.12 * std::sin(3 * u), std::cos(u)).normalized();
    pts.push_back(geometry::large_mesh_radius(spec, d) * d);
  }
  return geometry::Curve::from_polyline(pts);
}

}  // namespace

std::vector<HapticBenchRow> run_haptic_bench(const plugin::Registry& registry,
                                             const HapticBenchOptions& options,
                                             const std::function<void(const std::string&)>& progress) {
  const plugin::PluginEntry& master_entry = need(registry, VFIX_KIND_DEVICE, "sim_master");
  const plugin::PluginEntry& slave_entry = need(registry, VFIX_KIND_DEVICE, "sim_slave");
  std::vector<const plugin::PluginEntry*> fixture_entries;
  for (const std::string& f : options.fixtures)
    fixture_entries.push_back(&need(registry, VFIX_KIND_FIXTURE, f));

  std::vector<HapticBenchRow> rows;
  for (std::size_t size : options.sizes) {
    geometry::LargeMeshSpec spec;
    spec.target_triangles = size;
    spec.kind = geometry::SurfaceKind::kBumpy;
    if (progress) progress("generating a bumpy sphere of about " + std::to_string(size) + " triangles");
    const geometry::TriangleMesh mesh = geometry::make_large_mesh(spec);
    const Layout lay = layout(spec);
    const geometry::Curve curve = top_curve(spec);

    for (model::SurfaceBackend backend : options.backends) {
      HapticBenchRow row;
      row.triangles = mesh.triangles.size();
      row.backend = std::string(model::backend_name(backend));
      if (progress)
        progress(std::to_string(row.triangles) + " triangles, " + row.backend + ": building");

      const auto t0 = std::chrono::steady_clock::now();
      model::ModelLibrary models;
      std::string error;
      if (models.add_surface("surface", mesh, backend, &error) == nullptr ||
          models.add_curve("curve", curve, "surface", &error) == nullptr)
        throw std::runtime_error("vfix bench: " + error);
      row.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

      plugin::Host host;
      host.set_models(&models);
      ParamSet mp(*master_entry.desc);
      // 20 mm across the pole in 2 s (10 mm/s each way, 31 mm/s at the
      // middle of a sine sweep): an operator tracing the path. The hand
      // aims 0.5 mm above the surface; surface following pulls it down.
      const double z_mm = (lay.top_z + 0.0005) * 1e3;
      set(mp, "trajectory=line");
      set(mp, "point_a=(-10, 1, " + std::to_string(z_mm) + ") mm");
      set(mp, "point_b=(10, -1, " + std::to_string(z_mm) + ") mm");
      set(mp, "period=2 s");
      ParamSet sp(*slave_entry.desc);
      set(sp, "initial_position=(0, 0, " + std::to_string(z_mm + 5) + ") mm");
      // The slave moves in free space (sim_slave's environment ""): its
      // contact queries would be the simulator's cost, not the engine's.

      auto master = DeviceInstance::create(master_entry, mp, host, &error);
      if (!master) throw std::runtime_error("vfix bench: sim_master: " + error);
      auto slave = DeviceInstance::create(slave_entry, sp, host, &error);
      if (!slave) throw std::runtime_error("vfix bench: sim_slave: " + error);
      if (!master->configure(&error) || !master->activate(&error) ||
          !slave->configure(&error) || !slave->activate(&error))
        throw std::runtime_error("vfix bench: device: " + error);

      std::vector<FixtureInstance> fixtures;
      for (const plugin::PluginEntry* fe : fixture_entries) {
        auto f = FixtureInstance::create(*fe, ParamSet(*fe->desc), host, &error);
        if (!f) throw std::runtime_error("vfix bench: " + error);
        fixtures.push_back(std::move(*f));
      }
      std::vector<FixtureInstance*> ptrs;
      for (auto& f : fixtures) ptrs.push_back(&f);
      TeleopScene scene(*master, &*slave, ptrs);

      if (progress) progress(std::to_string(row.triangles) + " triangles, " + row.backend + ": running");
      LoopConfig paced;
      paced.rate_hz = options.rate_hz;
      paced.seconds = options.seconds;
      paced.rt.fifo = options.realtime;
      row.paced = HapticLoop(paced).run(scene);
      row.engaged_fraction = scene.stats().ticks > 0
                                 ? static_cast<double>(scene.stats().active_element_ticks) /
                                       static_cast<double>(scene.stats().ticks)
                                 : 0.0;
      LoopConfig free;
      free.free_run = true;
      free.seconds = options.free_seconds;
      row.free_run = HapticLoop(free).run(scene);
      // A failed engine invariant stopped a run early: its figures mean
      // nothing, and the failure is the news (core/check.hpp).
      for (const LoopReport* r : {&row.paced, &row.free_run})
        if (r->stop_reason == StopReason::invariant)
          throw std::runtime_error("vfix bench: " + r->invariant_failure);

      master->deactivate(&error);
      slave->deactivate(&error);
      rows.push_back(std::move(row));
      models.reclaim();
    }
  }
  return rows;
}

}  // namespace vfix::bench
