// The live view's decimation (engine/view/display_mesh.hpp) against CGAL's
// edge collapse, on the benchmark's bumpy spheres: time, memory and the
// two-sided error measured the same way for both (measure_display_error).
// Not built by default (CGAL's simplification is a heavy translation
// unit): cmake --build --preset release --target vfix_decimate_bench, then
//   build/release/bench/vfix_decimate_bench METHOD TRIANGLES
//   build/release/bench/vfix_decimate_bench write TRIANGLES FILE.ply (the mesh, in m)
// METHOD: meshopt | meshopt-first (the quick sloppy first pass) | cgal-gh (Garland-Heckbert plane quadrics) | cgal-lt
// (Lindstrom-Turk, CGAL's default). One method per process, so that the
// peak memory (VmHWM) is that method's. docs/benchmarks.md has the numbers.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include "geometry/closest_mesh.hpp"
#include "geometry/large_mesh_generator.hpp"
#include "geometry/mesh_io.hpp"
#include "view/display_mesh.hpp"

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

long status_kb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(field, 0) == 0) return std::atol(line.c_str() + std::string(field).size());
  return -1;
}

using K = CGAL::Simple_cartesian<double>;
using SM = CGAL::Surface_mesh<K::Point_3>;
namespace SMS = CGAL::Surface_mesh_simplification;

vfix::view::DisplayMesh cgal_decimate(const vfix::geometry::ClosestMesh& mesh, uint32_t limit,
                                      bool garland_heckbert) {
  SM sm;
  std::vector<SM::Vertex_index> vi;
  vi.reserve(mesh.vertex_count());
  for (const auto& v : mesh.vertices()) vi.push_back(sm.add_vertex(K::Point_3(v.x(), v.y(), v.z())));
  for (const auto& t : mesh.triangles()) sm.add_face(vi[t[0]], vi[t[1]], vi[t[2]]);
  // CGAL 5.5 counts edges: a closed triangle mesh has 1.5 edges per face.
  SMS::Count_stop_predicate<SM> stop(static_cast<std::size_t>(limit) * 3 / 2);
  if (garland_heckbert) {
    SMS::GarlandHeckbert_plane_policies<SM, K> gh(sm);
    SMS::edge_collapse(sm, stop, CGAL::parameters::get_cost(gh.get_cost()).get_placement(gh.get_placement()));
  } else {
    SMS::edge_collapse(sm, stop);
  }
  sm.collect_garbage();
  vfix::view::DisplayMesh d;
  d.source_vertices = static_cast<uint32_t>(mesh.vertex_count());
  d.source_triangles = static_cast<uint32_t>(mesh.triangle_count());
  d.decimated = true;
  d.method = garland_heckbert ? "CGAL edge_collapse, Garland-Heckbert" : "CGAL edge_collapse, Lindstrom-Turk";
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    d.xyz.push_back(static_cast<float>(p.x()));
    d.xyz.push_back(static_cast<float>(p.y()));
    d.xyz.push_back(static_cast<float>(p.z()));
  }
  for (auto f : sm.faces())
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) d.indices.push_back(static_cast<uint32_t>(v));
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "write") {
    // The benchmark mesh as a file, for `vfix run --model` by hand.
    vfix::geometry::LargeMeshSpec spec;
    spec.target_triangles = std::strtoull(argv[2], nullptr, 10);
    spec.kind = vfix::geometry::SurfaceKind::kBumpy;
    std::string error;
    if (!vfix::geometry::write_mesh(argv[3], vfix::geometry::make_large_mesh(spec), 1.0, &error)) {
      std::fprintf(stderr, "vfix_decimate_bench: %s\n", error.c_str());
      return 1;
    }
    return 0;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: vfix_decimate_bench meshopt|meshopt-first|cgal-gh|cgal-lt TRIANGLES\n");
    return 2;
  }
  const std::string method = argv[1];
  vfix::geometry::LargeMeshSpec spec;
  spec.target_triangles = std::strtoull(argv[2], nullptr, 10);
  spec.kind = vfix::geometry::SurfaceKind::kBumpy;
  // A file instead of a count: that mesh (in m), as `vfix run --model` loads it.
  std::shared_ptr<const vfix::geometry::ClosestMesh> mesh;
  if (std::string(argv[2]).find('.') != std::string::npos) {
    vfix::geometry::MeshLoadError error;
    auto loaded = vfix::geometry::load_mesh(argv[2], {}, &error);
    if (!loaded) {
      std::fprintf(stderr, "vfix_decimate_bench: %s: %s\n", argv[2], error.message.c_str());
      return 1;
    }
    mesh = vfix::geometry::ClosestMesh::build(loaded->mesh);
  } else {
    mesh = vfix::geometry::ClosestMesh::build(vfix::geometry::make_large_mesh(spec));
  }
  const long rss0 = status_kb("VmRSS:");
  const vfix::view::DecimateOptions o;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  vfix::view::DisplayMesh d;
  double cpu_decimation = 0;
  if (method == "meshopt") {
    vfix::view::DecimateOptions unmeasured = o;
    unmeasured.max_error_samples = 0;
    d = vfix::view::make_display_mesh(mesh, unmeasured);
    cpu_decimation = cpu_seconds() - cpu0;
  } else if (method == "meshopt-first") {
    vfix::view::DecimateOptions unmeasured = o;
    unmeasured.max_error_samples = 0;
    d = vfix::view::make_first_pass_display_mesh(mesh, unmeasured);
    cpu_decimation = cpu_seconds() - cpu0;
  } else if (method == "cgal-gh" || method == "cgal-lt") {
    d = cgal_decimate(*mesh, o.max_triangles, method == "cgal-gh");
    d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu_decimation = cpu_seconds() - cpu0;
  } else {
    std::fprintf(stderr, "vfix_decimate_bench: unknown method '%s'\n", method.c_str());
    return 2;
  }
  const long hwm_decimation = status_kb("VmHWM:");
  const double cpu1 = cpu_seconds();
  vfix::view::measure_display_error(*mesh, d, o.max_error_samples);
  const double cpu_error = cpu_seconds() - cpu1;
  const long hwm = status_kb("VmHWM:");
  // Triangles facing inwards (the spheres are star-shaped about 0: the
  // outward normal has a positive radial part): flips the decimation made.
  std::size_t flipped = 0, reversed = 0, flat = 0;
  for (uint32_t t = 0; t < d.triangles(); ++t) {
    auto p = [&](uint32_t k) {
      const uint32_t v = d.indices[3 * t + k];
      return vfix::geometry::Vec3(d.xyz[3 * v], d.xyz[3 * v + 1], d.xyz[3 * v + 2]);
    };
    const vfix::geometry::Vec3 n = (p(1) - p(0)).cross(p(2) - p(0));
    const double c = n.normalized().dot((p(0) + p(1) + p(2)).normalized());
    if (c <= 0) ++flipped;
    if (c <= -0.5) ++reversed;
    if (!(n.norm() > 1e-14)) ++flat;
  }
  std::printf("triangles facing inwards: %zu (%zu by more than 120 degrees), zero-area %zu\n",
              flipped, reversed, flat);
  std::printf("%s: %zu -> %u triangles (%u vertices), decimation %.2f s wall %.2f s CPU, "
              "peak +%.0f MB over the mesh's %.0f MB (+%.0f MB with the error's), error max %.4f mm mean %.4f mm on %llu "
              "samples (%.2f s wall %.2f s CPU)\n",
              d.method.c_str(), mesh->triangle_count(), d.triangles(), d.vertices(), d.seconds,
              cpu_decimation,
              (hwm_decimation - rss0) / 1024.0, rss0 / 1024.0, (hwm - rss0) / 1024.0, d.max_error * 1e3, d.mean_error * 1e3,
              static_cast<unsigned long long>(d.error_samples), d.error_seconds, cpu_error);
  return 0;
}
