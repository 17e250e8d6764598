// The mesh the live view draws (docs/view.md, "Large meshes"): a surface
// model as it is when it has at most kMaxDisplayTriangles triangles, else
// decimated by meshoptimizer's edge-collapse simplifier (meshopt_simplify,
// with meshopt_simplifySloppy where it cannot reach the budget), and the
// decimated surface's measured distance to the model. Never on the haptic
// thread: a MeshDecimator does it on its own thread, after the loop has
// started, and keeps what it made per model geometry so that a reload of an
// unchanged model, or a live update (the registration moves the vertices
// and keeps the triangles), does not decimate again. Known weakness of
// meshoptimizer 0.18's collapse: fold-overs, 1-3 % of the triangles facing
// inwards (docs/benchmarks.md, "Decimation for the live view").
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace vfix::geometry {
class ClosestMesh;
}

namespace vfix::view {

// The page's triangle budget per mesh: a 500k-triangle mesh is 12 MB of
// vertices and indices on the socket and draws at interactive rates in a
// software-rendered (SwiftShader) browser.
inline constexpr uint32_t kMaxDisplayTriangles = 500000;

struct DisplayMesh {
  std::vector<float> xyz;         // m, 3 per vertex
  std::vector<uint32_t> indices;  // 3 per triangle, into xyz
  // Per display vertex, the source mesh's vertex it is (meshoptimizer keeps
  // a subset of the vertices, never moves one): what a live update, which
  // moves the vertices of an unchanged topology, regathers.
  std::vector<uint32_t> source_vertex;
  uint32_t source_vertices = 0, source_triangles = 0;
  bool decimated = false;
  // "meshoptimizer simplify", "meshoptimizer simplify+sloppy" (the
  // simplifier stopped above the budget: the sloppy one finished), or with
  // " (topology reused)" for a live update's moved vertices.
  std::string method;
  // m: the two-sided distance between the decimated surface and the
  // source, on error_samples points: the source's vertices to the decimated
  // surface, and the decimated triangles' centroids and edge midpoints to
  // the source (vfix's closest-point query both ways). max is the larger
  // of the two sides' maxima; mean is over all samples.
  double max_error = 0, mean_error = 0;
  uint64_t error_samples = 0;
  // A quick first pass (make_first_pass_display_mesh): the decimation
  // thread is making the proper one. Its error is not measured (NaN).
  bool provisional = false;
  double seconds = 0;        // s, the decimation (or the regather)
  double error_seconds = 0;  // s, the error measurement
  uint32_t triangles() const noexcept { return static_cast<uint32_t>(indices.size() / 3); }
  uint32_t vertices() const noexcept { return static_cast<uint32_t>(xyz.size() / 3); }
};

struct DecimateOptions {
  uint32_t max_triangles = kMaxDisplayTriangles;
  // Upper bound on the error's sample points per side (a stride over the
  // source vertices and the decimated triangles): the measurement of a 4M
  // mesh stays under a second. 0: not measured (NaN).
  uint32_t max_error_samples = 250000;
  // Sources above this many triangles get a quick first pass (sloppy, in
  // a fraction of a second) sent before the edge-collapse one, which takes
  // ~1 s of CPU per million triangles: the page shows the model at once.
  // 0: never.
  uint64_t first_pass_over = 4ull * kMaxDisplayTriangles;
};

// [any thread but the haptic one] `mesh` as the page gets it: as it is (not
// decimated, no error) at or under the budget, else decimated to at most
// max_triangles triangles with its error measured.
DisplayMesh make_display_mesh(const std::shared_ptr<const geometry::ClosestMesh>& mesh,
                              const DecimateOptions& options = {});

// [any thread but the haptic one] The quick look of a mesh over the budget:
// meshopt_simplifySloppy straight to max_triangles, provisional, its error
// not measured.
DisplayMesh make_first_pass_display_mesh(const std::shared_ptr<const geometry::ClosestMesh>& mesh,
                                         const DecimateOptions& options = {});

// [any thread but the haptic one] `topology`'s triangles over `mesh`'s
// vertices (same vertex count and triangles as topology's source: a live
// update), its error measured again.
DisplayMesh regather_display_mesh(const DisplayMesh& topology,
                                  const std::shared_ptr<const geometry::ClosestMesh>& mesh,
                                  const DecimateOptions& options = {});

// [any thread but the haptic one] Measures `d`'s error against `source`
// (fills max_error, mean_error, error_samples, error_seconds), on at most
// max_samples points a side; 0: not measured (NaN).
void measure_display_error(const geometry::ClosestMesh& source, DisplayMesh& d,
                           uint32_t max_samples);

// Content hashes: a model reloaded from an unchanged file has the same
// geometry hash; a live update keeps the topology hash.
uint64_t geometry_hash(const geometry::ClosestMesh& mesh) noexcept;
uint64_t topology_hash(const geometry::ClosestMesh& mesh) noexcept;

struct MeshDecimatorStats {
  uint64_t decimated = 0;   // meshes decimated from scratch
  uint64_t regathered = 0;  // live updates: the kept topology over moved vertices
  uint64_t reused = 0;      // geometry already decimated (a reload of an unchanged model)
  uint64_t first_passes = 0;  // quick first passes sent before the proper one
};

// The view's decimation worker and its cache. find() is cheap and never
// waits for a decimation: the caller (the view's main-thread scene
// encoding) sends a "pending" model and encodes the scene again once
// ready_count() has moved.
class MeshDecimator {
 public:
  explicit MeshDecimator(DecimateOptions options = {});
  ~MeshDecimator();  // waits for a decimation under way (meshoptimizer cannot be cancelled)
  MeshDecimator(const MeshDecimator&) = delete;
  MeshDecimator& operator=(const MeshDecimator&) = delete;

  const DecimateOptions& options() const noexcept { return o_; }
  // [any] The display mesh of `mesh` when it is made (a provisional one
  // while the first pass is all there is), else null (and it is queued,
  // once). Meshes at or under the budget are the caller's to send
  // as they are: asking for one queues it all the same (a copy).
  std::shared_ptr<const DisplayMesh> find(const std::shared_ptr<const geometry::ClosestMesh>& mesh);
  // [any] Goes up by one each time a queued mesh is made, and once more
  // before for its first pass (DecimateOptions::first_pass_over).
  uint64_t ready_count() const noexcept { return ready_.load(std::memory_order_acquire); }
  // [any] Blocks until the queue is empty and nothing is under way (tests,
  // and the replay's tests).
  void wait_idle();
  MeshDecimatorStats stats() const;

 private:
  void run();
  struct Made {
    const geometry::ClosestMesh* key;
    std::weak_ptr<const geometry::ClosestMesh> alive;  // key is this mesh, not a reused address
    std::shared_ptr<const DisplayMesh> display;
  };
  struct Cached {
    uint64_t geometry, topology;
    uint32_t vertices, triangles;
    std::shared_ptr<const DisplayMesh> display;
  };
  const Made* made_locked(const geometry::ClosestMesh* key) const;

  DecimateOptions o_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<std::shared_ptr<const geometry::ClosestMesh>> queue_;
  const geometry::ClosestMesh* working_ = nullptr;
  std::vector<Made> made_;      // by mesh address, the live meshes' display meshes
  std::vector<Cached> cache_;   // by content, the last few (newest last)
  MeshDecimatorStats stats_;
  std::atomic<uint64_t> ready_{0};
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace vfix::view
