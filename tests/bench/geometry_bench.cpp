// Closest point per query on large closed meshes: CGAL's AABB tree, plain
// Embree and the vfix coherent query, measured side by side in one run.
// Every query is timed on its own (TSC) into a preallocated buffer; the
// median, p90, p99 and mean are exported as counters, and a summary with the
// ratios (Embree / coherent, CGAL / coherent) is printed at the end.
//
//   vfix_geometry_bench [--sizes=10k,100k,1M,4M] [--qualities=medium]
//                       [--surface=bumpy|smooth] [--queries=20000]
//                       [--step-mm=1] [--no-cgal] [google benchmark flags]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_timer.hpp"
#include "geometry/cgal_aabb_closest.hpp"
#include "geometry/coherent_closest.hpp"
#include "geometry/embree_closest.hpp"
#include "geometry/embree_coherent_closest.hpp"
#include "geometry/large_mesh_generator.hpp"
#include "geometry/query_workloads.hpp"

namespace {

using namespace vfix::geometry;
namespace vb = vfix::bench;

struct Options {
  std::vector<size_t> sizes = {10000, 100000, 1000000, 4000000};
  std::vector<EmbreeQuality> qualities = {EmbreeQuality::kMedium};
  SurfaceKind kind = SurfaceKind::kBumpy;
  size_t queries = 20000;
  double step = 0.001;  // m per trajectory query
  bool cgal = true;
};
Options g_opt;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One mesh size at a time, with everything built on it (the 4M world takes
// ~2 GB; the previous size is released first).
struct World {
  size_t target = 0;
  std::shared_ptr<const ClosestMesh> mesh;
  std::map<EmbreeQuality, std::shared_ptr<const EmbreeScene>> scenes;
  std::map<EmbreeQuality, double> scene_build_s;
  std::unique_ptr<CgalAabbClosest> cgal;
  std::shared_ptr<const ObbTree> obb;
  double mesh_build_s = 0, cgal_build_s = 0, obb_build_s = 0;
  std::vector<Vec3> random, trajectory;
};
std::unique_ptr<World> g_world;

World& world(size_t target) {
  if (g_world && g_world->target == target) return *g_world;
  g_world.reset();
  auto w = std::make_unique<World>();
  w->target = target;
  auto t0 = std::chrono::steady_clock::now();
  w->mesh = ClosestMesh::build(make_large_mesh({.target_triangles = target, .kind = g_opt.kind}));
  w->mesh_build_s = seconds_since(t0);
  for (EmbreeQuality q : g_opt.qualities) {
    t0 = std::chrono::steady_clock::now();
    w->scenes[q] = std::make_shared<EmbreeScene>(w->mesh, q);
    w->scene_build_s[q] = seconds_since(t0);
  }
  t0 = std::chrono::steady_clock::now();
  w->obb = std::make_shared<const ObbTree>(w->mesh);
  w->obb_build_s = seconds_since(t0);
  if (g_opt.cgal) {
    t0 = std::chrono::steady_clock::now();
    w->cgal = std::make_unique<CgalAabbClosest>(w->mesh);
    w->cgal_build_s = seconds_since(t0);
  }
  w->random = random_points_near_surface(*w->mesh, g_opt.queries, 0.010, 42);
  EmbreeClosest guide(w->scenes.begin()->second);
  TrajectorySpec spec;
  spec.count = g_opt.queries;
  spec.step = g_opt.step;
  spec.seed = 43;
  w->trajectory = surface_trajectory(*w->mesh, guide, spec);
  std::fprintf(stderr, "# %zu triangles: mesh+topology+normals %.2f s", w->mesh->triangle_count(), w->mesh_build_s);
  for (auto& [q, s] : w->scene_build_s) std::fprintf(stderr, ", embree %s %.2f s", to_string(q), s);
  std::fprintf(stderr, ", obb tree %.2f s (depth %u)", w->obb_build_s, w->obb->depth());
  if (w->cgal) std::fprintf(stderr, ", cgal %.2f s", w->cgal_build_s);
  std::fprintf(stderr, "\n");
  g_world = std::move(w);
  return *g_world;
}

enum class Workload { kRandom, kTrajectory };
const char* to_string(Workload w) { return w == Workload::kRandom ? "random" : "trajectory"; }

enum class Kind { kCgal, kEmbree, kEmbreeCoherent, kCoherent };
struct Method {
  std::string name;  // cgal, embree-medium, embree-coherent-medium, coherent
  Kind kind;
  EmbreeQuality quality = EmbreeQuality::kMedium;
  bool coherent() const { return kind == Kind::kCoherent || kind == Kind::kEmbreeCoherent; }
};

struct Row {
  size_t triangles;
  Workload workload;
  std::string method;
  vb::Percentiles p;
  double walk_steps = 0, corrections = 0;  // per query, coherent only
};
std::vector<Row> g_rows;

void run(benchmark::State& st, size_t target, Workload wl, Method m) {
  World& w = world(target);
  std::unique_ptr<ClosestPointQuery> owned;
  const ClosestPointQuery* q = nullptr;
  switch (m.kind) {
    case Kind::kCgal: q = w.cgal.get(); break;
    case Kind::kEmbree: owned = std::make_unique<EmbreeClosest>(w.scenes.at(m.quality)); break;
    case Kind::kEmbreeCoherent: owned = std::make_unique<EmbreeCoherentClosest>(w.scenes.at(m.quality)); break;
    case Kind::kCoherent: owned = std::make_unique<CoherentClosest>(w.obb); break;
  }
  if (owned) q = owned.get();
  const std::vector<Vec3>& pts = wl == Workload::kRandom ? w.random : w.trajectory;
  std::vector<uint64_t> samples;
  samples.reserve(pts.size() * 8);
  QueryState state;
  double sink = 0;
  for (const Vec3& p : pts) sink += q->closest(p, state).distance;  // warm caches, prime the state
  const QueryState warm = state;
  for (auto _ : st) {
    for (const Vec3& p : pts) {
      const uint64_t t0 = vb::ticks();
      const ClosestPoint r = q->closest(p, state);
      const uint64_t t1 = vb::ticks();
      samples.push_back(t1 - t0);
      sink += r.distance;
    }
  }
  benchmark::DoNotOptimize(sink);
  const double n = static_cast<double>(samples.size());
  Row row{w.mesh->triangle_count(), wl, m.name, vb::percentiles(samples)};
  if (m.coherent()) {
    row.walk_steps = static_cast<double>(state.walk_steps - warm.walk_steps) / n;
    row.corrections = static_cast<double>(state.corrections - warm.corrections) / n;
    st.counters["walk_steps"] = row.walk_steps;
    st.counters["corrections"] = row.corrections;
  }
  st.counters["median_us"] = row.p.median * 1e6;
  st.counters["p90_us"] = row.p.p90 * 1e6;
  st.counters["p99_us"] = row.p.p99 * 1e6;
  st.counters["mean_us"] = row.p.mean * 1e6;
  st.counters["triangles"] = static_cast<double>(row.triangles);
  st.SetItemsProcessed(static_cast<int64_t>(samples.size()));
  g_rows.push_back(row);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  size_t a = 0;
  while (a <= s.size()) {
    const size_t b = std::min(s.find(',', a), s.size());
    if (b > a) out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

size_t parse_size(const std::string& s) {
  double v = std::stod(s);
  if (s.back() == 'k' || s.back() == 'K') v *= 1e3;
  if (s.back() == 'M' || s.back() == 'm') v *= 1e6;
  return static_cast<size_t>(v);
}

// Our flags first; the rest go to Google Benchmark.
void parse_options(int& argc, char** argv) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* key) -> const char* {
      const size_t n = std::strlen(key);
      return a.compare(0, n, key) == 0 ? argv[i] + n : nullptr;
    };
    if (const char* v = value("--sizes=")) {
      g_opt.sizes.clear();
      for (const auto& s : split(v)) g_opt.sizes.push_back(parse_size(s));
    } else if (const char* v2 = value("--qualities=")) {
      g_opt.qualities.clear();
      for (const auto& s : split(v2)) {
        g_opt.qualities.push_back(s == "low" ? EmbreeQuality::kLow
                                  : s == "high" ? EmbreeQuality::kHigh
                                                : EmbreeQuality::kMedium);
      }
    } else if (const char* v3 = value("--surface=")) {
      g_opt.kind = std::string(v3) == "smooth" ? SurfaceKind::kSmooth : SurfaceKind::kBumpy;
    } else if (const char* v4 = value("--queries=")) {
      g_opt.queries = std::stoul(v4);
    } else if (const char* v5 = value("--step-mm=")) {
      g_opt.step = 1e-3 * std::stod(v5);
    } else if (a == "--no-cgal") {
      g_opt.cgal = false;
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
}

const Row* find(size_t tri, Workload wl, const std::string& method) {
  for (const Row& r : g_rows) {
    if (r.triangles == tri && r.workload == wl && r.method == method) return &r;
  }
  return nullptr;
}

void print_summary() {
  std::printf("\nClosest point per query (us), %s surface, %zu queries x iterations, trajectory %.3g mm/query, "
              "timer overhead %.3f us included\n",
              g_opt.kind == SurfaceKind::kBumpy ? "bumpy" : "smooth", g_opt.queries, g_opt.step * 1e3,
              vb::timer_overhead_seconds() * 1e6);
  std::printf("| triangles | workload | method | median | p90 | p99 | mean | walk steps | corrections |\n");
  std::printf("|---:|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : g_rows) {
    std::printf("| %zu | %s | %s | %.3f | %.3f | %.3f | %.3f | %s | %s |\n", r.triangles, to_string(r.workload),
                r.method.c_str(), r.p.median * 1e6, r.p.p90 * 1e6, r.p.p99 * 1e6, r.p.mean * 1e6,
                r.method.find("coherent") != std::string::npos ? std::to_string(r.walk_steps).substr(0, 5).c_str() : "",
                r.method.find("coherent") != std::string::npos ? std::to_string(r.corrections).substr(0, 6).c_str() : "");
  }
  std::printf("\nRatios, measured side by side (how many times faster the coherent query is)\n");
  std::printf("| triangles | workload | vs | embree/coherent median | embree/coherent p99 | cgal/coherent median | cgal/coherent p99 |\n");
  std::printf("|---:|---|---|---:|---:|---:|---:|\n");
  for (const Row& r : g_rows) {
    if (r.method != "coherent") continue;
    for (EmbreeQuality eq : g_opt.qualities) {
    const std::string q = to_string(eq);
    const Row* e = find(r.triangles, r.workload, "embree-" + q);
    const Row* c = find(r.triangles, r.workload, "cgal");
    std::printf("| %zu | %s | embree-%s | %s | %s | %s | %s |\n", r.triangles, to_string(r.workload), q.c_str(),
                e ? std::to_string(e->p.median / r.p.median).substr(0, 5).c_str() : "-",
                e ? std::to_string(e->p.p99 / r.p.p99).substr(0, 5).c_str() : "-",
                c ? std::to_string(c->p.median / r.p.median).substr(0, 5).c_str() : "-",
                c ? std::to_string(c->p.p99 / r.p.p99).substr(0, 5).c_str() : "-");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  parse_options(argc, argv);
  vb::seconds_per_tick();  // calibrate before anything is timed
  std::vector<Method> methods;
  if (g_opt.cgal) methods.push_back({"cgal", Kind::kCgal});
  for (EmbreeQuality q : g_opt.qualities) methods.push_back({std::string("embree-") + to_string(q), Kind::kEmbree, q});
  for (EmbreeQuality q : g_opt.qualities) {
    methods.push_back({std::string("embree-coherent-") + to_string(q), Kind::kEmbreeCoherent, q});
  }
  methods.push_back({"coherent", Kind::kCoherent});
  // Size-major order: each mesh is built once, and the methods on one
  // workload run next to each other (same machine state for the ratios).
  for (size_t size : g_opt.sizes) {
    for (Workload wl : {Workload::kRandom, Workload::kTrajectory}) {
      for (const Method& m : methods) {
        const std::string name = "closest/" + std::to_string(size) + "/" + to_string(wl) + "/" + m.name;
        benchmark::RegisterBenchmark(name.c_str(), run, size, wl, m)->Iterations(2)->Unit(benchmark::kMillisecond);
      }
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  g_world.reset();
  print_summary();
  return 0;
}
