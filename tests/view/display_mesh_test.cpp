// The live view's display meshes (engine/view/display_mesh.hpp): a mesh
// under the budget goes as it is; one over it is decimated to the budget,
// stays on the surface and keeps a valid topology; the decimation thread
// caches per geometry (a reload) and regathers a live update's moved
// vertices over the kept topology; the scene message says what was done.
// Sizes are small (a 120k-triangle source, a 30k budget; a quarter of that
// under the sanitizers): the budget is an option, so the code paths are
// the 1M-triangle ones.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "../unit/concurrency/sanitizer_build.hpp"
#include "geometry/closest_mesh.hpp"
#include "geometry/large_mesh_generator.hpp"
#include "model/model.hpp"
#include "model/model_library.hpp"
#include "view/display_mesh.hpp"
#include "view/frames.hpp"

namespace vfix::view {
namespace {

using geometry::ClosestMesh;
using geometry::Vec3;

constexpr size_t kSource = test::kSanitized ? 30000 : 120000;
constexpr uint32_t kBudget = test::kSanitized ? 8000 : 30000;

geometry::LargeMeshSpec bumpy(size_t triangles) {
  geometry::LargeMeshSpec spec;
  spec.target_triangles = triangles;
  spec.kind = geometry::SurfaceKind::kBumpy;
  return spec;
}

std::shared_ptr<const ClosestMesh> bumpy_mesh(size_t triangles) {
  return ClosestMesh::build(geometry::make_large_mesh(bumpy(triangles)));
}

// The topology checks every display mesh must pass: indices in range,
// every vertex used, no triangle naming a vertex twice, and (almost) no
// zero-area triangles.
void expect_valid(const DisplayMesh& d) {
  ASSERT_EQ(d.indices.size() % 3, 0u);
  ASSERT_EQ(d.xyz.size(), 3u * d.vertices());
  std::vector<bool> used(d.vertices(), false);
  size_t repeated = 0, flat = 0;
  for (uint32_t t = 0; t < d.triangles(); ++t) {
    const uint32_t* i = &d.indices[3 * t];
    for (int a = 0; a < 3; ++a) {
      ASSERT_LT(i[a], d.vertices()) << "triangle " << t;
      used[i[a]] = true;
    }
    if (i[0] == i[1] || i[1] == i[2] || i[2] == i[0]) ++repeated;
    auto p = [&](uint32_t v) { return Vec3(d.xyz[3 * v], d.xyz[3 * v + 1], d.xyz[3 * v + 2]); };
    const double area2 = (p(i[1]) - p(i[0])).cross(p(i[2]) - p(i[0])).norm();
    if (area2 < 1e-14) ++flat;  // m^2: below (0.1 um)^2
  }
  EXPECT_EQ(repeated, 0u);
  EXPECT_LE(flat, d.triangles() / 1000) << "a flood of degenerate triangles";
  for (uint32_t v = 0; v < d.vertices(); ++v) ASSERT_TRUE(used[v]) << "vertex " << v << " unused";
}

// Triangles of a mesh of the bumpy sphere (centred at 0) that face inwards.
size_t inward_facing(const DisplayMesh& d) {
  size_t n = 0;
  for (uint32_t t = 0; t < d.triangles(); ++t) {
    auto p = [&](int k) {
      const uint32_t v = d.indices[3 * t + k];
      return Vec3(d.xyz[3 * v], d.xyz[3 * v + 1], d.xyz[3 * v + 2]);
    };
    if ((p(1) - p(0)).cross(p(2) - p(0)).dot(p(0) + p(1) + p(2)) <= 0) ++n;
  }
  return n;
}

TEST(DisplayMesh, AMeshUnderTheBudgetIsSentUntouched) {
  const auto mesh = bumpy_mesh(12000);
  const DisplayMesh d = make_display_mesh(mesh, {static_cast<uint32_t>(mesh->triangle_count() + 1)});
  EXPECT_FALSE(d.decimated);
  EXPECT_TRUE(d.method.empty());
  ASSERT_EQ(d.triangles(), mesh->triangle_count());
  ASSERT_EQ(d.vertices(), mesh->vertex_count());
  EXPECT_EQ(std::memcmp(d.indices.data(), mesh->triangles().data(), d.indices.size() * 4), 0);
  for (size_t i = 0; i < mesh->vertex_count(); ++i)
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(d.xyz[3 * i + a], static_cast<float>(mesh->vertices()[i][a]));
  // Exactly at the budget is under it too.
  EXPECT_FALSE(make_display_mesh(mesh, {static_cast<uint32_t>(mesh->triangle_count())}).decimated);
}

TEST(DisplayMesh, DecimatedToTheBudgetOnTheSurfaceWithAValidTopology) {
  const auto mesh = bumpy_mesh(kSource);
  ASSERT_GT(mesh->triangle_count(), 3u * kBudget);
  const DisplayMesh d = make_display_mesh(mesh, {kBudget});
  ASSERT_TRUE(d.decimated);
  EXPECT_EQ(d.method, "meshoptimizer simplify");
  EXPECT_LE(d.triangles(), kBudget);
  // Not a flood of removed triangles either: close to the budget.
  EXPECT_GE(d.triangles(), kBudget * 9 / 10);
  expect_valid(d);
  // Every display vertex is a source vertex, unmoved.
  ASSERT_EQ(d.source_vertex.size(), d.vertices());
  for (uint32_t v = 0; v < d.vertices(); ++v) {
    ASSERT_LT(d.source_vertex[v], mesh->vertex_count());
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(d.xyz[3 * v + a], static_cast<float>(mesh->vertices()[d.source_vertex[v]][a]));
  }
  // Turned-over triangles: the bumpy sphere is star-shaped about its
  // centre, so every outward normal has a positive radial part. meshoptimizer
  // 0.18 refuses a collapse that turns a triangle over by more than 90
  // degrees, but a triangle changed by several collapses can turn over in
  // steps: folds, 0.5 % of the triangles here and 1.6 % of the 1M sphere's
  // (docs/benchmarks.md; CGAL's edge collapse leaves none). A known
  // weakness held to what it is, not a promise of none.
  EXPECT_LE(inward_facing(d), d.triangles() / 100);
  // The bound: a chord of length h across a surface of curvature radius R
  // sags h^2 / (8 R). The bumps (+-2 mm at 9 per radian on a 30 mm sphere)
  // curve at radius ~ 1 / (A k^2) = 1 / (2 mm * (9 / 30 mm)^2) = 5.6 mm;
  // the budget's triangles cover 4 pi (30 mm)^2 / 30000 = 0.38 mm^2, edges
  // ~0.9 mm, and a quadric simplifier stretches them where the surface is
  // flatter, up to ~3x: (2.8 mm)^2 / (8 * 5.6 mm) = 0.17 mm. 0.2 mm is 10 %
  // of the bump height; the mean must be far below it.
  const double bound = test::kSanitized ? 0.4e-3 : 0.2e-3;  // the ASan budget is 4x coarser
  EXPECT_GT(d.error_samples, 1000u);
  EXPECT_LE(d.max_error, bound);
  EXPECT_LE(d.mean_error, bound / 10);
  EXPECT_GT(d.max_error, 0);  // a decimation changes the surface: 0 would be a blind measure
  std::printf("decimated %zu -> %u triangles in %.3f s, error max %.4f mm mean %.5f mm (%.3f s)\n",
              mesh->triangle_count(), d.triangles(), d.seconds, d.max_error * 1e3,
              d.mean_error * 1e3, d.error_seconds);
}

TEST(DisplayMesh, TheErrorMeasureSeesASurfaceMovedAway) {
  // The measure is not blind: the decimated surface pushed out by 1 mm
  // along each vertex's radius (the sphere is centred at 0) measures ~1 mm.
  const auto mesh = bumpy_mesh(kSource / 4);
  DisplayMesh d = make_display_mesh(mesh, {kBudget / 4});
  ASSERT_TRUE(d.decimated);
  const double e0 = d.max_error;  // the decimation's own, added to or taken from the 1 mm
  for (uint32_t v = 0; v < d.vertices(); ++v) {
    Vec3 p(d.xyz[3 * v], d.xyz[3 * v + 1], d.xyz[3 * v + 2]);
    p += 1e-3 * p.normalized();
    for (int a = 0; a < 3; ++a) d.xyz[3 * v + a] = static_cast<float>(p[a]);
  }
  d.source_vertex.clear();  // moved: no longer source vertices
  measure_display_error(*mesh, d, 100000);
  EXPECT_GE(d.max_error, 1e-3 - e0);
  EXPECT_LE(d.max_error, 1e-3 + e0 + 1e-5);  // + float rounding of the moved vertices
  EXPECT_GT(d.mean_error, 0.8e-3);
}

TEST(DisplayMesh, AFirstPassIsQuickCoarserAndValid) {
  const auto mesh = bumpy_mesh(kSource / 2);
  DisplayMesh quick = make_first_pass_display_mesh(mesh, {kBudget / 2});
  ASSERT_TRUE(quick.decimated);
  EXPECT_TRUE(quick.provisional);
  EXPECT_EQ(quick.method, "meshoptimizer sloppy (first pass)");
  EXPECT_TRUE(std::isnan(quick.max_error));  // not measured: that is what makes it quick
  EXPECT_LE(quick.triangles(), kBudget / 2);
  EXPECT_GE(quick.triangles(), kBudget / 8);
  expect_valid(quick);
  measure_display_error(*mesh, quick, 100000);
  const DisplayMesh proper = make_display_mesh(mesh, {kBudget / 2});
  std::printf("first pass %u triangles in %.3f s, error max %.4f mm; proper %u in %.3f s, %.4f mm\n",
              quick.triangles(), quick.seconds, quick.max_error * 1e3, proper.triangles(),
              proper.seconds, proper.max_error * 1e3);
  // Clustering on a grid: a cluster's vertices merge into one of them, so
  // the surface moves by at most a cell's diagonal. For ~7k kept vertices
  // over the sphere's 11300 mm^2 the cells are ~1.2 mm (a 2 mm diagonal),
  // and across the surface it moves far less than along it: 1 mm, a
  // quarter of the bumps' 4 mm peak to peak.
  EXPECT_LE(quick.max_error, 1.0e-3);
  EXPECT_LE(proper.max_error, quick.max_error);
}

TEST(MeshDecimator, OnItsThreadCachedPerGeometryAndRegatheredForALiveUpdate) {
  MeshDecimator decimator({kBudget / 2, 250000, 0});
  geometry::TriangleMesh source = geometry::make_large_mesh(bumpy(kSource / 2));
  const auto first = ClosestMesh::build(source);
  // Not made yet: queued, and find() does not wait for it.
  EXPECT_EQ(decimator.find(first), nullptr);
  EXPECT_EQ(decimator.find(first), nullptr);  // queued once
  decimator.wait_idle();
  EXPECT_EQ(decimator.ready_count(), 1u);
  const auto made = decimator.find(first);
  ASSERT_NE(made, nullptr);
  EXPECT_TRUE(made->decimated);
  EXPECT_LE(made->triangles(), kBudget / 2);
  EXPECT_EQ(decimator.stats().decimated, 1u);

  // A reload of the unchanged model: another mesh object, the same
  // geometry: the same display mesh, not decimated again.
  const auto reloaded = ClosestMesh::build(source);
  EXPECT_EQ(decimator.find(reloaded), nullptr);
  decimator.wait_idle();
  EXPECT_EQ(decimator.find(reloaded), made);
  EXPECT_EQ(decimator.stats().reused, 1u);
  EXPECT_EQ(decimator.stats().decimated, 1u);

  // A live update: the registration moves the vertices and keeps the
  // triangles. The kept topology over the moved vertices.
  for (auto& v : source.vertices) v *= 1.01;
  const auto updated = ClosestMesh::build(source);
  EXPECT_EQ(decimator.find(updated), nullptr);
  decimator.wait_idle();
  const auto moved = decimator.find(updated);
  ASSERT_NE(moved, nullptr);
  EXPECT_EQ(decimator.stats().regathered, 1u);
  EXPECT_EQ(decimator.stats().decimated, 1u);
  EXPECT_EQ(moved->indices, made->indices);
  EXPECT_NE(moved->method.find("topology reused"), std::string::npos);
  for (uint32_t v = 0; v < moved->vertices(); ++v)
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(moved->xyz[3 * v + a],
                static_cast<float>(updated->vertices()[moved->source_vertex[v]][a]));
  // A uniform scale keeps the decimation as good as it was.
  EXPECT_LE(moved->max_error, made->max_error * 1.02 + 1e-9);
  EXPECT_EQ(decimator.ready_count(), 3u);
  EXPECT_EQ(decimator.stats().first_passes, 0u);
}

TEST(MeshDecimator, ALargeSourceGetsAFirstPassThenTheProperOne) {
  MeshDecimator decimator({kBudget / 2, 250000, kBudget});
  const auto mesh = bumpy_mesh(kSource / 2);
  ASSERT_GT(mesh->triangle_count(), kBudget);
  EXPECT_EQ(decimator.find(mesh), nullptr);
  decimator.wait_idle();
  EXPECT_EQ(decimator.stats().first_passes, 1u);
  EXPECT_EQ(decimator.ready_count(), 2u);  // the first pass, then the proper one
  const auto made = decimator.find(mesh);
  ASSERT_NE(made, nullptr);
  EXPECT_FALSE(made->provisional);
  EXPECT_EQ(made->method, "meshoptimizer simplify");
}

TEST(MeshDecimator, TheSceneSaysPendingThenDecimatedWithMethodAndError) {
  model::ModelLibrary library;
  std::string error;
  ASSERT_NE(library.add_surface("big", geometry::make_large_mesh(bumpy(kSource / 2)),
                                model::SurfaceBackend::kVfix, &error),
            nullptr)
      << error;
  ASSERT_NE(library.add_surface("small", geometry::make_large_mesh(bumpy(1200)),
                                model::SurfaceBackend::kVfix, &error),
            nullptr)
      << error;
  MeshDecimator decimator({kBudget / 2, 250000, 0});
  std::vector<std::string> meshes;
  bool pending = false;
  const auto scene = [&] {
    meshes.clear();
    return nlohmann::json::parse(
        encode_models_scene(&library, 7, {}, {}, false, &meshes, &decimator, &pending));
  };
  nlohmann::json j = scene();
  ASSERT_TRUE(pending);
  ASSERT_EQ(j["models"].size(), 2u);
  const nlohmann::json& big = j["models"][0];
  EXPECT_EQ(big["pending"], true);
  EXPECT_EQ(big["decimated"], false);
  EXPECT_EQ(big["displayed_triangles"], 0);
  ASSERT_EQ(meshes.size(), 1u);  // the small one only: it goes at once, whole
  EXPECT_EQ(j["models"][1]["decimated"], false);
  EXPECT_EQ(j["models"][1]["displayed_triangles"], j["models"][1]["triangles"]);

  decimator.wait_idle();
  j = scene();
  EXPECT_FALSE(pending);
  const nlohmann::json& done = j["models"][0];
  EXPECT_FALSE(done.contains("pending"));
  EXPECT_EQ(done["decimated"], true);
  EXPECT_LE(done["displayed_triangles"].get<uint32_t>(), kBudget / 2);
  EXPECT_GT(done["triangles"].get<uint32_t>(), kBudget / 2);
  EXPECT_EQ(done["decimation"]["method"], "meshoptimizer simplify");
  EXPECT_GT(done["decimation"]["max_error"].get<double>(), 0);
  EXPECT_LT(done["decimation"]["max_error"].get<double>(), 1e-3);
  EXPECT_EQ(done["decimation"]["limit"], kBudget / 2);
  ASSERT_EQ(meshes.size(), 2u);
  // The binary message carries the displayed triangles.
  uint32_t header[5];
  ASSERT_GE(meshes[0].size(), 20u);
  std::memcpy(header, meshes[0].data(), 20);
  EXPECT_EQ(header[2], 7u);  // generation
  EXPECT_EQ(header[4], done["displayed_triangles"].get<uint32_t>());
  EXPECT_EQ(meshes[0].size(), 20 + 12 * static_cast<size_t>(header[3]) + 12 * header[4]);
}

}  // namespace
}  // namespace vfix::view
