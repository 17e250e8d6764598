// The model room through the C table fixtures call (vfix_model_api): a
// coherent (cached) query answers as a fresh one does, a cache of any
// content is harmless, a replacement bumps the generation and is seen by
// the next query, and the triangle stiffness reaches the query.
#include "geometry/curve.hpp"
#include "geometry/phantom_generator.hpp"
#include "model/model.hpp"
#include "model/model_api.hpp"
#include "model/model_library.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

namespace vfix::model {
namespace {

using geometry::Vec3;

const vfix_model_api& api() { return *model_api(); }

vfix_surface_point surface_at(const vfix_model* m, const Vec3& p, vfix_query_cache* cache,
                              int32_t* status = nullptr) {
  vfix_surface_point sp{};
  sp.struct_size = sizeof sp;
  const double q[3] = {p.x(), p.y(), p.z()};
  const int32_t s = api().closest_surface(m, q, cache, &sp);
  if (status != nullptr) *status = s;
  else EXPECT_EQ(s, 0);
  return sp;
}
vfix_curve_point curve_at(const vfix_model* m, const Vec3& p, vfix_query_cache* cache) {
  vfix_curve_point cp{};
  cp.struct_size = sizeof cp;
  const double q[3] = {p.x(), p.y(), p.z()};
  EXPECT_EQ(api().closest_curve(m, q, cache, &cp), 0);
  return cp;
}
Vec3 v3(const double* a) { return Vec3(a[0], a[1], a[2]); }

struct Library : ::testing::Test {
  ModelLibrary lib;
  Model* surface = nullptr;
  Model* curve = nullptr;
  void SetUp() override {
    std::string error;
    surface = lib.add_surface("phantom", geometry::make_annotated_phantom({}), SurfaceBackend::kVfix,
                              &error);
    ASSERT_NE(surface, nullptr) << error;
    curve = lib.add_curve("path", geometry::Curve::from_polyline(geometry::make_phantom_curve({})),
                          "phantom", &error);
    ASSERT_NE(curve, nullptr) << error;
  }
  // A wandering tool near the phantom's top, as a haptic loop moves it.
  static std::vector<Vec3> walk(std::size_t n, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> step(0.0, 2e-4);
    std::vector<Vec3> out;
    Vec3 p(0.03, 0.03, 0.016);
    for (std::size_t i = 0; i < n; ++i) {
      p += Vec3(step(rng), step(rng), step(rng));
      p = p.cwiseMax(Vec3(-0.01, -0.01, -0.005)).cwiseMin(Vec3(0.07, 0.07, 0.03));
      out.push_back(p);
    }
    return out;
  }
};

TEST_F(Library, CachedSurfaceAndCurveQueriesEqualFreshOnes) {
  vfix_query_cache sc{}, cc{};
  for (const Vec3& p : walk(3000, 7)) {
    const vfix_surface_point a = surface_at(surface, p, &sc), b = surface_at(surface, p, nullptr);
    EXPECT_LT((v3(a.p_W) - v3(b.p_W)).norm(), 1e-12) << p.transpose();
    EXPECT_NEAR(a.signed_distance, b.signed_distance, 1e-12);
    const vfix_curve_point c = curve_at(curve, p, &cc), d = curve_at(curve, p, nullptr);
    EXPECT_LT((v3(c.p_W) - v3(d.p_W)).norm(), 1e-12);
    EXPECT_NEAR(c.distance, d.distance, 1e-12);
    EXPECT_NEAR(c.s, d.s, 1e-12);
  }
}

TEST_F(Library, ACacheOfAnyContentIsHarmless) {
  std::mt19937_64 rng(3);
  const auto points = walk(500, 11);
  for (std::size_t i = 0; i < points.size(); ++i) {
    vfix_query_cache junk;
    for (auto& w : junk.words) w = rng();
    if (i % 2 == 0) {
      // Looks like ours (the words a cache begins with, copied from a real
      // one) but points at a triangle and segment that do not exist.
      vfix_query_cache real{};
      surface_at(surface, points[i], &real);
      junk = real;
      junk.words[3] = 0xFFFFFFFFu - i;
    }
    vfix_query_cache junk_curve = junk;
    const vfix_surface_point a = surface_at(surface, points[i], &junk);
    const vfix_surface_point b = surface_at(surface, points[i], nullptr);
    EXPECT_LT((v3(a.p_W) - v3(b.p_W)).norm(), 1e-12);
    const vfix_curve_point c = curve_at(curve, points[i], &junk_curve);
    const vfix_curve_point d = curve_at(curve, points[i], nullptr);
    EXPECT_LT((v3(c.p_W) - v3(d.p_W)).norm(), 1e-12);
  }
}

TEST_F(Library, ReplacingTheSurfaceBumpsTheGenerationAndTheNextQuerySeesIt) {
  EXPECT_EQ(api().generation(surface), 0u);
  vfix_query_cache cache{};
  const geometry::PhantomParams pp;
  const Vec3 p(0.03, 0.03, geometry::phantom_height(pp, 0.03, 0.03) + 0.001);
  const vfix_surface_point before = surface_at(surface, p, &cache);
  EXPECT_GT(before.signed_distance, 0.0);
  // The same phantom 2 mm higher, replacing it; and, for reference, as a
  // model of its own.
  geometry::TriangleMesh up = geometry::make_annotated_phantom({});
  for (Vec3& v : up.vertices) v.z() += 0.002;
  std::string error;
  const Model* reference = lib.add_surface("raised", up, SurfaceBackend::kVfix, &error);
  ASSERT_NE(reference, nullptr) << error;
  surface->replace_surface(build_surface(up, SurfaceBackend::kVfix));
  EXPECT_EQ(api().generation(surface), 1u);
  EXPECT_EQ(surface->generation(), 1u);
  // The old cache names the old generation: the query starts afresh on the
  // new geometry and answers as the reference does.
  const vfix_surface_point after = surface_at(surface, p, &cache);
  const vfix_surface_point expected = surface_at(reference, p, nullptr);
  EXPECT_LT((v3(after.p_W) - v3(expected.p_W)).norm(), 1e-12);
  EXPECT_NEAR(after.signed_distance, expected.signed_distance, 1e-12);
  EXPECT_LT(after.signed_distance, 0.0);  // now 1 mm inside
  lib.reclaim();
  const vfix_surface_point again = surface_at(surface, p, &cache);
  EXPECT_LT((v3(again.p_W) - v3(expected.p_W)).norm(), 1e-12);
  EXPECT_EQ(api().generation(curve), 0u);
  EXPECT_THROW(curve->replace_surface(nullptr), std::logic_error);
}

TEST_F(Library, TheTriangleStiffnessReachesTheQueryAndNaNMeansNone) {
  // The generated phantom: soft everywhere but the inclusion at the top's middle.
  const geometry::PhantomParams pp;
  auto above = [&](double x, double y) { return Vec3(x, y, geometry::phantom_height(pp, x, y) + 5e-4); };
  EXPECT_EQ(surface_at(surface, above(0.030, 0.030), nullptr).stiffness, 1500.0);
  EXPECT_EQ(surface_at(surface, above(0.050, 0.010), nullptr).stiffness, 300.0);
  EXPECT_EQ(surface_at(surface, Vec3(0.030, 0.030, -0.05), nullptr).stiffness, 300.0);  // bottom
  std::string error;
  const Model* plain =
      lib.add_surface("plain", geometry::make_phantom({}), SurfaceBackend::kVfix, &error);
  ASSERT_NE(plain, nullptr) << error;
  EXPECT_TRUE(std::isnan(surface_at(plain, above(0.030, 0.030), nullptr).stiffness));
}

TEST_F(Library, RefusalsLeaveTheAnswerUntouchedAndAShortStructGetsOnlyWhatFits) {
  vfix_surface_point sp{};
  sp.struct_size = sizeof sp;
  sp.signed_distance = 42.0;
  const double nan_q[3] = {std::nan(""), 0, 0};
  EXPECT_NE(api().closest_surface(surface, nan_q, nullptr, &sp), 0);
  EXPECT_EQ(sp.signed_distance, 42.0);
  const double q[3] = {0.03, 0.03, 0.05};
  EXPECT_NE(api().closest_surface(curve, q, nullptr, &sp), 0);  // a curve is no surface
  vfix_curve_point cp{};
  cp.struct_size = sizeof cp;
  EXPECT_NE(api().closest_curve(surface, q, nullptr, &cp), 0);
  // An ABI 1.0-sized reader: stiffness (the last field) is not written.
  vfix_surface_point small{};
  small.struct_size = offsetof(vfix_surface_point, stiffness);
  small.stiffness = -1.0;
  EXPECT_EQ(api().closest_surface(surface, q, nullptr, &small), 0);
  EXPECT_EQ(small.stiffness, -1.0);
  EXPECT_EQ(small.struct_size, offsetof(vfix_surface_point, stiffness));
  EXPECT_GT(small.p_W[2], 0.0);
}

}  // namespace
}  // namespace vfix::model
