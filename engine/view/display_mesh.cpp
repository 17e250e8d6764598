#include "view/display_mesh.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include <meshoptimizer.h>

#include "geometry/closest_mesh.hpp"
#include "geometry/embree_coherent_closest.hpp"
#include "geometry/embree_scene.hpp"

namespace vfix::view {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A word-at-a-time mix (not cryptographic): 24 MB of a 1M-triangle mesh in
// a few milliseconds. Collisions would only make the view reuse another
// mesh's decimation, and the vertex and triangle counts are compared too.
uint64_t mix(uint64_t h, const void* data, std::size_t bytes) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t i = 0;
  for (; i + 8 <= bytes; i += 8) {
    uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * 0x100000001b3ull;
    h ^= h >> 29;
  }
  for (; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

std::vector<float> positions(const geometry::ClosestMesh& mesh) {
  const auto& v = mesh.vertices();
  std::vector<float> xyz(v.size() * 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int a = 0; a < 3; ++a) xyz[3 * i + a] = static_cast<float>(v[i][a]);
  return xyz;
}

}  // namespace

uint64_t geometry_hash(const geometry::ClosestMesh& mesh) noexcept {
  const auto& v = mesh.vertices();
  return mix(topology_hash(mesh), v.data(), v.size() * sizeof(v[0]));
}

uint64_t topology_hash(const geometry::ClosestMesh& mesh) noexcept {
  const auto& t = mesh.triangles();
  return mix(0xcbf29ce484222325ull ^ mesh.vertex_count(), t.data(), t.size() * sizeof(t[0]));
}

void measure_display_error(const geometry::ClosestMesh& source, DisplayMesh& d,
                           uint32_t max_samples) {
  const auto t0 = Clock::now();
  d.max_error = d.mean_error = 0;
  d.error_samples = 0;
  if (max_samples == 0) {  // not to be measured
    d.max_error = d.mean_error = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  if (d.indices.empty() || source.empty()) return;
  // Both surfaces get one of vfix's exact closest-point backends, built
  // here (the model's own query may be freed by a live update while this
  // runs): Embree's BVH at low build quality over the meshes' ClosestMesh,
  // the same exact point-triangle answer as the haptic thread's OBB tree
  // (geometry/closest_point.hpp), at a fraction of the build time (0.1 s
  // against 4 s for 1M triangles, measured; 1-core build within 20 % of
  // the 2-core one, so it takes no more CPU from the loop than a
  // one-thread build would).
  geometry::TriangleMesh shown;
  shown.vertices.resize(d.vertices());
  for (std::size_t i = 0; i < shown.vertices.size(); ++i)
    shown.vertices[i] = geometry::Vec3(d.xyz[3 * i], d.xyz[3 * i + 1], d.xyz[3 * i + 2]);
  shown.triangles.resize(d.triangles());
  for (std::size_t t = 0; t < shown.triangles.size(); ++t)
    shown.triangles[t] = {d.indices[3 * t], d.indices[3 * t + 1], d.indices[3 * t + 2]};
  const auto shown_mesh = geometry::ClosestMesh::build(shown);
  const geometry::EmbreeCoherentClosest to_shown(
      std::make_shared<const geometry::EmbreeScene>(shown_mesh, geometry::EmbreeQuality::kLow));
  // A non-owning alias: `source` outlives this call.
  const geometry::EmbreeCoherentClosest to_source(std::make_shared<const geometry::EmbreeScene>(
      std::shared_ptr<const geometry::ClosestMesh>(std::shared_ptr<void>(), &source),
      geometry::EmbreeQuality::kLow));
  double sum = 0;
  uint64_t n = 0;
  auto take = [&](const geometry::ClosestPoint& c) {
    if (!c.valid()) return;
    d.max_error = std::max(d.max_error, c.distance);
    sum += c.distance;
    ++n;
  };
  // The source's vertices to the decimated surface: what the decimation
  // cut away (a bump flattened, a gap).
  {
    const auto& v = source.vertices();
    const std::size_t stride = std::max<std::size_t>(1, (v.size() + max_samples - 1) / max_samples);
    geometry::QueryState state;
    for (std::size_t i = 0; i < v.size(); i += stride) take(to_shown.closest(v[i], state));
  }
  // The decimated triangles' centroids and edge midpoints to the source:
  // what the decimation added (a triangle bridging a concavity). The
  // corners too, unless they are source vertices (meshoptimizer's are:
  // distance 0 by construction; a simplifier that moves vertices, as the
  // comparison's CGAL runs do, has them measured).
  if (d.source_vertex.empty() || d.source_vertex.size() != shown.vertices.size()) {
    const std::size_t stride =
        std::max<std::size_t>(1, (shown.vertices.size() + max_samples - 1) / max_samples);
    geometry::QueryState state;
    for (std::size_t i = 0; i < shown.vertices.size(); i += stride)
      take(to_source.closest(shown.vertices[i], state));
  }
  {
    const std::size_t nt = shown.triangles.size();
    const std::size_t stride = std::max<std::size_t>(1, (4 * nt + max_samples - 1) / max_samples);
    geometry::QueryState state;
    for (std::size_t t = 0; t < nt; t += stride) {
      const auto& tri = shown.triangles[t];
      const geometry::Vec3 a = shown.vertices[tri[0]], b = shown.vertices[tri[1]],
                           c = shown.vertices[tri[2]];
      take(to_source.closest((a + b + c) / 3, state));
      take(to_source.closest((a + b) / 2, state));
      take(to_source.closest((b + c) / 2, state));
      take(to_source.closest((c + a) / 2, state));
    }
  }
  d.error_samples = n;
  d.mean_error = n > 0 ? sum / static_cast<double>(n) : 0;
  d.error_seconds = seconds_since(t0);
}

namespace {

DisplayMesh decimate(const std::shared_ptr<const geometry::ClosestMesh>& mesh,
                     const DecimateOptions& o, bool first_pass) {
  const auto t0 = Clock::now();
  DisplayMesh d;
  const auto& tris = mesh->triangles();
  d.source_vertices = static_cast<uint32_t>(mesh->vertex_count());
  d.source_triangles = static_cast<uint32_t>(tris.size());
  std::vector<float> xyz = positions(*mesh);
  if (tris.size() <= o.max_triangles) {
    d.xyz = std::move(xyz);
    d.indices.resize(tris.size() * 3);
    std::memcpy(d.indices.data(), tris.data(), d.indices.size() * sizeof(uint32_t));
    d.seconds = seconds_since(t0);
    return d;
  }
  static_assert(sizeof(geometry::Triangle) == 3 * sizeof(unsigned int));
  const auto* in = reinterpret_cast<const unsigned int*>(tris.data());
  const std::size_t in_count = tris.size() * 3;
  const std::size_t target = static_cast<std::size_t>(o.max_triangles) * 3;
  std::vector<unsigned int> out(in_count);
  // No error limit (1 = the mesh's whole extent): the budget is what stops
  // it. Edge collapses by quadric error keep the vertices where they were,
  // so the page's surface passes through the model's own vertices.
  float relative = 0;
  std::size_t n = in_count;
  if (first_pass) {
    // The quick look: vertex clustering on a grid, ~20x faster than the
    // edge collapses, coarser (a cluster's triangles vanish or fan).
    std::copy(in, in + in_count, out.begin());
    d.method = "meshoptimizer sloppy (first pass)";
    d.provisional = true;
  } else {
    n = meshopt_simplify(out.data(), in, in_count, xyz.data(), xyz.size() / 3, 3 * sizeof(float),
                         target, 1.0f, 0, &relative);
    d.method = "meshoptimizer simplify";
  }
  // The simplifier stops where every collapse left would break the
  // topology (many borders, non-manifold edges); the sloppy one clusters
  // vertices on a grid and always reaches a count, coarser where it acts.
  for (int attempt = 0; n > target && attempt < 4; ++attempt) {
    std::vector<unsigned int> again(n);
    const std::size_t want = target - target / 10 * static_cast<std::size_t>(attempt);
    n = meshopt_simplifySloppy(again.data(), out.data(), n, xyz.data(), xyz.size() / 3,
                               3 * sizeof(float), want - want % 3, 1.0f, &relative);
    std::copy(again.begin(), again.begin() + static_cast<std::ptrdiff_t>(n), out.begin());
    if (!first_pass) d.method = "meshoptimizer simplify+sloppy";
  }
  out.resize(std::min(n, target) - std::min(n, target) % 3);
  // Only the vertices the triangles use, renumbered in first-use order.
  std::vector<uint32_t> remap(mesh->vertex_count(), UINT32_MAX);
  d.indices.resize(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    uint32_t& r = remap[out[i]];
    if (r == UINT32_MAX) {
      r = static_cast<uint32_t>(d.source_vertex.size());
      d.source_vertex.push_back(out[i]);
    }
    d.indices[i] = r;
  }
  d.xyz.resize(d.source_vertex.size() * 3);
  for (std::size_t i = 0; i < d.source_vertex.size(); ++i)
    std::memcpy(&d.xyz[3 * i], &xyz[3 * static_cast<std::size_t>(d.source_vertex[i])],
                3 * sizeof(float));
  d.decimated = true;
  d.seconds = seconds_since(t0);
  if (first_pass)
    d.max_error = d.mean_error = std::numeric_limits<double>::quiet_NaN();  // not measured
  else
    measure_display_error(*mesh, d, o.max_error_samples);
  return d;
}

}  // namespace

DisplayMesh make_display_mesh(const std::shared_ptr<const geometry::ClosestMesh>& mesh,
                              const DecimateOptions& o) {
  return decimate(mesh, o, false);
}

DisplayMesh make_first_pass_display_mesh(const std::shared_ptr<const geometry::ClosestMesh>& mesh,
                                         const DecimateOptions& o) {
  return decimate(mesh, o, true);
}

DisplayMesh regather_display_mesh(const DisplayMesh& topology,
                                  const std::shared_ptr<const geometry::ClosestMesh>& mesh,
                                  const DecimateOptions& o) {
  if (!topology.decimated || mesh->vertex_count() != topology.source_vertices ||
      mesh->triangle_count() != topology.source_triangles)
    return make_display_mesh(mesh, o);
  const auto t0 = Clock::now();
  DisplayMesh d;
  d.indices = topology.indices;
  d.source_vertex = topology.source_vertex;
  d.source_vertices = topology.source_vertices;
  d.source_triangles = topology.source_triangles;
  d.decimated = true;
  const std::string tail = " (topology reused)";
  d.method = topology.method.size() >= tail.size() &&
                     topology.method.compare(topology.method.size() - tail.size(), tail.size(), tail) == 0
                 ? topology.method
                 : topology.method + tail;
  const auto& v = mesh->vertices();
  d.xyz.resize(d.source_vertex.size() * 3);
  for (std::size_t i = 0; i < d.source_vertex.size(); ++i)
    for (int a = 0; a < 3; ++a) d.xyz[3 * i + a] = static_cast<float>(v[d.source_vertex[i]][a]);
  d.seconds = seconds_since(t0);
  measure_display_error(*mesh, d, o.max_error_samples);
  return d;
}

MeshDecimator::MeshDecimator(DecimateOptions options) : o_(options) {
  thread_ = std::thread([this] { run(); });
}

MeshDecimator::~MeshDecimator() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  thread_.join();
}

const MeshDecimator::Made* MeshDecimator::made_locked(const geometry::ClosestMesh* key) const {
  for (const Made& m : made_) {
    if (m.key != key) continue;
    const auto alive = m.alive.lock();
    if (alive && alive.get() == key) return &m;
  }
  return nullptr;
}

std::shared_ptr<const DisplayMesh> MeshDecimator::find(
    const std::shared_ptr<const geometry::ClosestMesh>& mesh) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const Made* m = made_locked(mesh.get())) return m->display;
  if (working_ != mesh.get() &&
      std::none_of(queue_.begin(), queue_.end(), [&](const auto& q) { return q.get() == mesh.get(); })) {
    queue_.push_back(mesh);
    wake_.notify_one();
  }
  return nullptr;
}

void MeshDecimator::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [&] { return stop_ || (queue_.empty() && working_ == nullptr); });
}

MeshDecimatorStats MeshDecimator::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void MeshDecimator::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (stop_) break;
    std::shared_ptr<const geometry::ClosestMesh> mesh = std::move(queue_.front());
    queue_.pop_front();
    working_ = mesh.get();
    const std::vector<Cached> cache = cache_;
    lock.unlock();

    const uint64_t geometry = geometry_hash(*mesh), topology = topology_hash(*mesh);
    const auto nv = static_cast<uint32_t>(mesh->vertex_count());
    const auto nt = static_cast<uint32_t>(mesh->triangle_count());
    std::shared_ptr<const DisplayMesh> display;
    int how = 0;  // 0 made, 1 regathered, 2 reused
    for (const Cached& c : cache)
      if (c.geometry == geometry && c.vertices == nv && c.triangles == nt) {
        display = c.display;
        how = 2;
      }
    if (!display) {
      const Cached* same_topology = nullptr;
      for (const Cached& c : cache)
        if (c.topology == topology && c.vertices == nv && c.triangles == nt) same_topology = &c;
      // An exception (an allocation failing) leaves the model pending: the
      // page says "decimating" and the run goes on.
      try {
        if (same_topology != nullptr && same_topology->display->decimated) {
          display = std::make_shared<const DisplayMesh>(
              regather_display_mesh(*same_topology->display, mesh, o_));
          how = 1;
        } else {
          if (o_.first_pass_over > 0 && nt > o_.first_pass_over) {
            auto quick = std::make_shared<const DisplayMesh>(make_first_pass_display_mesh(mesh, o_));
            std::lock_guard<std::mutex> first(mutex_);
            std::erase_if(made_, [](const Made& m) { return m.alive.expired(); });
            made_.push_back({mesh.get(), mesh, std::move(quick)});
            ++stats_.first_passes;
            ready_.fetch_add(1, std::memory_order_acq_rel);
          }
          bool stopping;
          {
            std::lock_guard<std::mutex> check(mutex_);
            stopping = stop_;
          }
          if (!stopping) display = std::make_shared<const DisplayMesh>(make_display_mesh(mesh, o_));
        }
      } catch (const std::exception&) {
        display = nullptr;
      }
    }

    // The queue's reference goes before the lock is taken: when the model
    // has been replaced meanwhile, this frees its old mesh, and a find() on
    // the main thread should not wait for that.
    const geometry::ClosestMesh* key = mesh.get();
    const std::weak_ptr<const geometry::ClosestMesh> alive = mesh;
    mesh.reset();
    lock.lock();
    working_ = nullptr;
    // Forget the meshes that are gone (a replaced model's old geometry).
    std::erase_if(made_, [&](const Made& m) { return m.alive.expired() || m.key == key; });
    // A failed one is kept too (null): find() says "not made" without
    // queueing it again and again.
    if (!alive.expired()) made_.push_back({key, alive, display});
    if (display) {
      if (how != 2) {
        std::erase_if(cache_, [&](const Cached& c) { return c.geometry == geometry; });
        cache_.push_back({geometry, topology, nv, nt, display});
        // A few models' worth: each entry is ~20 bytes per displayed triangle.
        if (cache_.size() > 4) cache_.erase(cache_.begin());
      }
      (how == 0 ? stats_.decimated : how == 1 ? stats_.regathered : stats_.reused) += 1;
      ready_.fetch_add(1, std::memory_order_acq_rel);
    }
    if (queue_.empty()) idle_.notify_all();
  }
  idle_.notify_all();
}

}  // namespace vfix::view
