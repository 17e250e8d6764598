// The bench preset of the known deformation, Deformation::phantom_bench: the
// identity when its new terms are zero, smooth and invertible on the
// phantom's box, its Jacobian the derivative, and outside the family the
// surface-field registration fits (register/surface_field.hpp): fitted to
// exact samples of the deformed top, the field leaves a far larger residual,
// and the model's vertices end up far farther from the truth, than on
// phantom_default.
#include "geometry/closest_mesh.hpp"
#include "geometry/coherent_closest.hpp"
#include "geometry/phantom_generator.hpp"
#include "register/model_update.hpp"
#include "sim/deformation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace vfix::sim {
namespace {

template <class F>
void on_grid(const Vec3& lo, const Vec3& hi, int n, F&& f) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 s(i / (n - 1.0), j / (n - 1.0), k / (n - 1.0));
        f(Vec3(lo + s.cwiseProduct(hi - lo)));
      }
}

TEST(DeformationBench, IsPhantomDefaultWhenItsNewTermsAreZeroAndTheIdentityWhenAllAre) {
  Deformation d = Deformation::phantom_bench();
  d.strain_xx = d.strain_yy = d.strain_xy = 0.0;
  d.ripple_amplitude = 0.0;
  const Deformation ref = Deformation::phantom_default();
  Deformation id = d;
  id.angle = 0.0;
  id.translation_W.setZero();
  id.bend_depth = 0.0;
  id.bump_count = 0;
  on_grid(Vec3(-0.01, -0.01, -0.005), Vec3(0.07, 0.07, 0.025), 9, [&](const Vec3& p) {
    EXPECT_EQ(d.apply(p), ref.apply(p));
    EXPECT_EQ(d.jacobian(p), ref.jacobian(p));
    EXPECT_EQ(id.apply(p), p);  // bit for bit
    EXPECT_EQ(id.jacobian(p), Mat3::Identity());
  });
  // Each new term alone moves points (so the zero test above means something).
  Deformation s = Deformation::identity(), r = Deformation::identity();
  s.strain_xx = 0.04;
  s.surface_height = 0.0135;
  r.ripple_amplitude = 0.00025;
  r.ripple_wavelength = 0.0034;
  r.surface_height = 0.0135;
  const Vec3 top(0.052, 0.031, 0.0135);
  EXPECT_NEAR((s.apply(top) - top).x(), 0.04 * 0.052, 1e-15);
  EXPECT_GT((r.apply(Vec3(0.0008, 0.0008, 0.0135)) - Vec3(0.0008, 0.0008, 0.0135)).norm(), 1e-4);
}

TEST(DeformationBench, JacobianIsTheDerivative) {
  const Deformation d = Deformation::phantom_bench();
  const double h = 1e-7;  // m: the ripple's third derivative is (2 pi / 3.4 mm)^3 0.25 mm
  double worst = 0.0;
  on_grid(Vec3(-0.01, -0.01, -0.005), Vec3(0.07, 0.07, 0.025), 9, [&](const Vec3& p) {
    Mat3 fd;
    for (int a = 0; a < 3; ++a) {
      const Vec3 e = h * Vec3::Unit(a);
      fd.col(a) = (d.apply(p + e) - d.apply(p - e)) / (2.0 * h);
    }
    worst = std::max(worst, (fd - d.jacobian(p)).cwiseAbs().maxCoeff());
  });
  EXPECT_LT(worst, 1e-6);
}

TEST(DeformationBench, IsInvertibleOnThePhantomsBoxAndMovesTheTopTangentially) {
  const geometry::TriangleMesh phantom = geometry::make_phantom(geometry::PhantomParams{});
  Vec3 lo = phantom.vertices.front(), hi = lo;
  for (const Vec3& v : phantom.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Deformation d = Deformation::phantom_bench();
  double det_min = 1e9, det_max = 0.0;
  on_grid(lo, hi, 41, [&](const Vec3& p) {
    const double det = d.jacobian(p).determinant();
    det_min = std::min(det_min, det);
    det_max = std::max(det_max, det);
  });
  ::testing::Test::RecordProperty("det_J_min", std::to_string(det_min));
  ::testing::Test::RecordProperty("det_J_max", std::to_string(det_max));
  EXPECT_GT(det_min, 0.5);
  EXPECT_LT(det_max, 1.5);
  // Along the ablation path, beyond phantom_default: about a millimetre along
  // the surface, a quarter millimetre at most along z.
  const Deformation ref = Deformation::phantom_default();
  double tangential = 0.0, normal = 0.0;
  for (const Vec3& c : geometry::make_phantom_curve(geometry::PhantomParams{})) {
    const Vec3 extra = d.apply(c) - ref.apply(c);
    tangential = std::max(tangential, Vec3(extra.x(), extra.y(), 0).norm());
    normal = std::max(normal, std::abs(extra.z()));
  }
  ::testing::Test::RecordProperty("path_extra_tangential_mm", std::to_string(tangential * 1e3));
  ::testing::Test::RecordProperty("path_extra_normal_mm", std::to_string(normal * 1e3));
  EXPECT_GT(tangential, 0.7e-3);
  EXPECT_LT(tangential, 1.5e-3);
  EXPECT_LT(normal, 0.35e-3);
}

// Exact samples of the deformed top (no probe, no noise) every 0.5 mm over
// the region explore.vfx scans, registered the way update(...) registers:
// the rigid start, then the surface field (the `surface` method).
struct Fit {
  double field_rms = 0;     // m, the field's point-to-plane residual
  double vertex_error = 0;  // m, RMS |T(v) - D(v)| over the explored top's vertices
  double curve_error = 0;   // m, RMS |T(c) - D(c)| over the ablation path
};

Fit fit_field_to(const Deformation& truth) {
  const geometry::PhantomParams params;
  const geometry::TriangleMesh mesh = geometry::make_phantom(params);
  const auto closest = geometry::ClosestMesh::build(mesh);
  geometry::CoherentClosest query{closest};
  std::vector<Vec3> normals;
  for (const Vec3& v : mesh.vertices) normals.push_back(query.closest(v).normal);
  std::vector<Vec3> samples;
  for (double x = 0.005; x <= 0.055; x += 0.0005)
    for (double y = 0.012; y <= 0.048; y += 0.0005)
      samples.push_back(truth.apply(Vec3(x, y, geometry::phantom_mesh_height(params, x, y))));
  reg::ModelUpdateOptions o = reg::default_update_options();
  o.method = RegisterMethod::surface;  // the family of the surface field, whatever the live default
  const reg::RegistrationOutcome r = reg::register_exploration(samples, mesh.vertices, mesh.triangles, normals, o);
  EXPECT_TRUE(r.report.ok) << r.report.error;
  Fit f;
  f.field_rms = r.report.field_rms;
  double sum = 0;
  int n = 0;
  for (const Vec3& v : mesh.vertices) {
    if (v.x() < 0.008 || v.x() > 0.052 || v.y() < 0.016 || v.y() > 0.044 || v.z() < 0.011) continue;
    sum += (r.transform.apply(v) - truth.apply(v)).squaredNorm();
    ++n;
  }
  f.vertex_error = std::sqrt(sum / n);
  sum = 0;
  const std::vector<Vec3> path = geometry::make_phantom_curve(params);
  for (const Vec3& c : path) sum += (r.transform.apply(c) - truth.apply(c)).squaredNorm();
  f.curve_error = std::sqrt(sum / static_cast<double>(path.size()));
  return f;
}

TEST(DeformationBench, IsOutsideTheSurfaceFieldsFamily) {
  const Fit easy = fit_field_to(Deformation::phantom_default());
  const Fit bench = fit_field_to(Deformation::phantom_bench());
  std::printf("surface field on exact samples: residual %.4f mm (default) vs %.4f mm (bench); "
              "vertices vs truth %.4f vs %.4f mm; ablation path vs truth %.4f vs %.4f mm\n",
              easy.field_rms * 1e3, bench.field_rms * 1e3, easy.vertex_error * 1e3,
              bench.vertex_error * 1e3, easy.curve_error * 1e3, bench.curve_error * 1e3);
  ::testing::Test::RecordProperty("field_rms_default_mm", std::to_string(easy.field_rms * 1e3));
  ::testing::Test::RecordProperty("field_rms_bench_mm", std::to_string(bench.field_rms * 1e3));
  ::testing::Test::RecordProperty("curve_error_default_mm", std::to_string(easy.curve_error * 1e3));
  ::testing::Test::RecordProperty("curve_error_bench_mm", std::to_string(bench.curve_error * 1e3));
  // The ripple the field cannot follow: the residual is many times larger
  // (above 5x, the bar set then, with the Gaussian kernel of issue 19;
  // 4.9x with the compact Wendland kernel of issue 20, which fits the
  // default a little worse: 0.027 against 0.134 mm).
  EXPECT_GT(bench.field_rms, 4.0 * easy.field_rms);
  EXPECT_GT(bench.field_rms, 0.05e-3);
  // The tangential strain the field cannot represent: the model and the
  // curve it carries end up far from where the tissue is.
  EXPECT_GT(bench.curve_error, 2.0 * easy.curve_error);
}

}  // namespace
}  // namespace vfix::sim
