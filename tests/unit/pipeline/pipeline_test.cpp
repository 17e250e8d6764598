#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

#include "explore/exploration_sample.hpp"
#include "geometry/closest_mesh.hpp"
#include "geometry/coherent_closest.hpp"
#include "geometry/curve_fit_error.hpp"
#include "geometry/phantom_generator.hpp"
#include "model/model.hpp"
#include "register/digitised_curve.hpp"
#include "cli/run_report.hpp"
#include "register/model_update.hpp"
#include "sim/deformation.hpp"

namespace vfix::reg {
namespace {

Points rows(const std::vector<Vec3>& v) {
  Points p(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return p;
}

// The live update's defaults, with the rigid start budgeted by its
// evaluations alone: its wall-clock cap would make the outcome depend on
// the machine's load (and the sanitizers' slowness).
ModelUpdateOptions options() {
  ModelUpdateOptions o = default_update_options();
  o.start.max_seconds = 0;
  o.method = RegisterMethod::surface;  // these tests are about the surface field (the live default is nicp)
  return o;
}

// The phantom and its deformed twin, as the simulator has them.
struct Phantom {
  geometry::PhantomParams params;
  geometry::TriangleMesh mesh = geometry::make_phantom(params);
  sim::Deformation truth = sim::Deformation::phantom_default();
  std::shared_ptr<const geometry::ClosestMesh> closest = geometry::ClosestMesh::build(mesh);
  geometry::CoherentClosest query{closest};

  // Points on the top, every `step` in x and `line` in y, over the region
  // the exploration script scans (in the a-priori frame), then deformed.
  std::vector<Vec3> explored(double step, double line, double noise, uint32_t seed) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0, noise);
    std::vector<Vec3> out;
    for (double x = 0.005; x <= 0.055; x += step)
      for (double y = 0.012; y <= 0.048; y += line) {
        const Vec3 top(x, y, geometry::phantom_mesh_height(params, x, y));
        out.push_back(truth.apply(top) + Vec3(n(rng), n(rng), n(rng)));
      }
    return out;
  }
  std::vector<Vec3> normals() const {
    std::vector<Vec3> out;
    for (const Vec3& v : mesh.vertices) out.push_back(query.closest(v).normal);
    return out;
  }
  // RMS of |T(v) - D(v)| over the top vertices inside the explored region.
  template <class F>
  double vertex_error(const F& transform) const {
    double sum = 0;
    int n = 0;
    for (const Vec3& v : mesh.vertices) {
      if (v.x() < 0.008 || v.x() > 0.052 || v.y() < 0.016 || v.y() > 0.044 || v.z() < 0.011) continue;
      sum += (transform(v) - truth.apply(v)).squaredNorm();
      ++n;
    }
    return std::sqrt(sum / n);
  }
};

TEST(Pipeline, DigitisedCurveIsCarriedIntoTheModelFrameAndFitted) {
  const Phantom ph;
  // A laser scan of the undeformed top, 0.05 mm noise, in the scanner's
  // frame: 20 degrees about z and 40 mm away.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.35, Vec3(0.1, 0.2, 1).normalized()).toRotationMatrix();
  const Vec3 t(0.04, -0.01, 0.005);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 5e-5);
  std::vector<Vec3> scan, model;
  for (double x = 0.002; x <= 0.058; x += 0.0012)
    for (double y = 0.002; y <= 0.058; y += 0.0012) {
      const Vec3 p(x, y, geometry::phantom_mesh_height(ph.params, x, y));
      scan.push_back(R * p + t + Vec3(noise(rng), noise(rng), noise(rng)));
    }
  // P_a: the model's top, on a grid of its own (not the scan's points).
  for (double x = 0.001; x <= 0.059; x += 0.001)
    for (double y = 0.001; y <= 0.059; y += 0.001)
      model.emplace_back(x, y, geometry::phantom_mesh_height(ph.params, x, y));
  // The digitiser's points (0.5 mm noise per axis), in the scanner's frame.
  std::vector<Vec3> digitised;
  for (const Vec3& p : geometry::digitise_phantom_curve(ph.params)) digitised.push_back(R * p + t);
  CpdOptions o;
  o.method = CpdMethod::rigid;
  o.scale = false;
  o.w = 0.05;
  const DigitisedCurveResult r = register_digitised_curve(rows(model), rows(scan), digitised, o);
  // T1 undoes the scanner's motion.
  EXPECT_LT((r.T1.rotation() - R.transpose()).norm(), 5e-3);  // measured 2.2e-3 (0.13 deg)
  // The fit's RMS is the digitiser's noise (0.5 mm per axis: 0.87 mm in 3-d
  // less what the spline follows); the paper measured 0.73 mm.
  EXPECT_GT(r.fit_rms, 0.4e-3);
  EXPECT_LT(r.fit_rms, 0.9e-3);
  // And the fitted curve is close to the true one.
  const std::vector<Vec3> truth = geometry::make_phantom_curve(ph.params);
  const geometry::FitError e = geometry::measure_fit_error(r.fit.curve, truth);
  EXPECT_LT(e.rms, 0.3e-3) << "fit RMS " << r.fit_rms * 1e3 << " mm";
  std::printf("T1: %d iterations, scan RMS %.3f mm; curve fit RMS %.3f mm, fitted vs true %.3f mm\n",
              r.iterations, r.scan_rms * 1e3, r.fit_rms * 1e3, e.rms * 1e3);
}

TEST(Pipeline, SurfaceFieldRecoversTheDeformationWhereCpdSlides) {
  const Phantom ph;
  const std::vector<Vec3> ex = ph.explored(0.0005, 0.003, 2e-5, 1);
  const std::vector<Vec3> normals = ph.normals();
  ModelUpdateOptions o = options();
  ASSERT_EQ(o.method, RegisterMethod::surface);
  const RegistrationOutcome field =
      register_exploration(ex, ph.mesh.vertices, ph.mesh.triangles, normals, o, &ph.query);
  ASSERT_TRUE(field.report.ok) << field.report.error;
  EXPECT_TRUE(field.report.quality.trustworthy) << quality_line(field.report.quality);
  o.method = RegisterMethod::cpd;
  // Plain CPD runs on every vertex of the phantom (the paper's way), 200
  // iterations take seconds; its slide shows long before.
  o.cpd.max_iterations = 40;
  const RegistrationOutcome cpd =
      register_exploration(ex, ph.mesh.vertices, ph.mesh.triangles, normals, o, &ph.query);
  ASSERT_TRUE(cpd.report.ok) << cpd.report.error;
  const double e_field = ph.vertex_error([&](const Vec3& v) { return field.transform.apply(v); });
  const double e_cpd = ph.vertex_error([&](const Vec3& v) { return cpd.transform.apply(v); });
  const double e_none = ph.vertex_error([](const Vec3& v) { return v; });
  std::printf("model vertices vs the true deformation: a-priori %.3f mm, CPD non-rigid %.3f mm, "
              "surface field %.3f mm\n  surface (%.2f s): %s\n  cpd (%.2f s, %d iterations): %s\n", e_none * 1e3,
              e_cpd * 1e3, e_field * 1e3, field.report.seconds_register,
              quality_line(field.report.quality).c_str(), cpd.report.seconds_register,
              cpd.report.nonrigid_iterations, quality_line(cpd.report.quality).c_str());
  // Measured 0.39 mm (surface) against 4.2 mm (plain CPD on every vertex,
  // 40 iterations; 1.9 mm after 200) and 1.96 mm (a-priori): why the
  // surface method is the live default. The end-to-end test holds the
  // issue's targets on the simulated exploration.
  EXPECT_LT(e_field, 0.5 * e_cpd);
  EXPECT_LT(e_field, 0.5 * e_none);
  EXPECT_LT(field.report.field_rms, 0.1e-3);
  // Plain CPD on a patch of the organ assumes full overlap: the report says
  // so, and the gate would refuse it.
  EXPECT_FALSE(cpd.report.quality.trustworthy) << quality_line(cpd.report.quality);
}

TEST(Pipeline, UpdateModelSwapsTheSurfaceAndItsCurve) {
  const Phantom ph;
  model::Model surface("surface", model::build_surface(ph.mesh, model::SurfaceBackend::kVfix));
  const std::vector<Vec3> path = geometry::make_phantom_curve(ph.params);
  model::Model curve("path", model::build_curve(geometry::Curve::from_polyline(path),
                                                 surface.surface_now()));
  // An exploration data set: samples in contact at the deformed surface.
  std::vector<explore::ExplorationSample> samples;
  for (const Vec3& p : ph.explored(0.0005, 0.003, 0, 2)) {
    explore::ExplorationSample s;
    s.in_contact = true;
    s.contact_W = p;
    samples.push_back(s);
  }
  model::Model* curves[] = {&curve};
  const ModelUpdateReport r = update_model(surface, curves, samples, options());
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.swapped) << cli::format_update_line(r);
  EXPECT_EQ(r.method, "surface");
  EXPECT_EQ(r.generation, 1u);
  EXPECT_EQ(cli::format_update_line(r).find("refused"), std::string::npos) << cli::format_update_line(r);
  std::printf("%s\n", cli::format_update_line(r).c_str());
  EXPECT_EQ(surface.generation(), 1u);
  EXPECT_EQ(curve.generation(), 1u);
  EXPECT_LT(r.rms_after, 0.1e-3);
  EXPECT_GT(r.rms_before, 0.5e-3);  // measured 0.82 mm
  // The curve moved with the model, to where the tissue took it.
  const auto& moved = curve.curve_now()->curve.vertices();
  double sum = 0;
  for (std::size_t i = 0; i < path.size(); ++i) sum += (moved[i] - ph.truth.apply(path[i])).squaredNorm();
  // Measured 0.53 mm, from 2.0 mm before (exact contacts over the
  // scanned region, no probe).
  EXPECT_LT(std::sqrt(sum / static_cast<double>(path.size())), 1.0e-3);
  // Too few contacts: refused, the model left alone.
  samples.resize(10);
  const ModelUpdateReport few = update_model(surface, curves, samples, options());
  EXPECT_FALSE(few.ok);
  EXPECT_NE(few.error.find("contact points"), std::string::npos) << few.error;
  EXPECT_EQ(surface.generation(), 1u);
}

// The samples of an exploration: in contact at each point.
std::vector<explore::ExplorationSample> in_contact(const std::vector<Vec3>& points) {
  std::vector<explore::ExplorationSample> samples;
  for (const Vec3& p : points) {
    explore::ExplorationSample s;
    s.in_contact = true;
    s.contact_W = p;
    samples.push_back(s);
  }
  return samples;
}

// The gate (issue 20): an update whose result is not trustworthy leaves the
// model and its curve as they were, and says so.
void expect_refused(const std::vector<Vec3>& points, const char* what) {
  SCOPED_TRACE(what);
  const Phantom ph;
  model::Model surface("surface", model::build_surface(ph.mesh, model::SurfaceBackend::kVfix));
  model::Model curve("path", model::build_curve(
                                 geometry::Curve::from_polyline(geometry::make_phantom_curve(ph.params)),
                                 surface.surface_now()));
  const model::SurfaceSnapshot* surface_before = surface.surface_now();
  const model::CurveSnapshot* curve_before = curve.curve_now();
  model::Model* curves[] = {&curve};
  const std::vector<explore::ExplorationSample> samples = in_contact(points);
  const ModelUpdateReport r = update_model(surface, curves, samples, options());
  const std::string line = cli::format_update_line(r);
  std::printf("%s: %s\n", what, line.c_str());
  ASSERT_TRUE(r.ok) << r.error;  // the registration ran: refused is not failed
  EXPECT_FALSE(r.swapped) << line;
  EXPECT_FALSE(r.quality.trustworthy) << line;
  EXPECT_EQ(r.generation, 0u);
  EXPECT_EQ(surface.generation(), 0u);
  EXPECT_EQ(curve.generation(), 0u);
  EXPECT_EQ(surface.surface_now(), surface_before);
  EXPECT_EQ(curve.curve_now(), curve_before);
  EXPECT_EQ(r.rms_after, r.rms_before);  // the model live is the old one
  EXPECT_NE(line.find("refused"), std::string::npos) << line;
  EXPECT_NE(line.find("the model stays at generation 0"), std::string::npos) << line;
  EXPECT_NE(line.find("untrustworthy: "), std::string::npos) << line;
  for (const Finding& f : r.quality.findings) {
    if (f.untrustworthy) {
      EXPECT_NE(line.find(f.code), std::string::npos) << f.code << ": " << line;
    }
  }
}

TEST(Pipeline, UpdateModelRefusesAnExplorationTurnedBeyondTheStartsRange) {
  const Phantom ph;
  // The deformed top as the exploration saw it, then turned 45 degrees
  // about a tilted axis through its centroid: past the rigid start's 30.
  std::vector<Vec3> points = ph.explored(0.0005, 0.003, 2e-5, 4);
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : points) c += p;
  c /= static_cast<double>(points.size());
  const Mat3 R = Eigen::AngleAxisd(M_PI / 4, Vec3(1, 0.5, 0.4).normalized()).toRotationMatrix();
  for (Vec3& p : points) p = R * (p - c) + c;
  expect_refused(points, "turned 45 degrees");
}

TEST(Pipeline, UpdateModelRefusesAnExplorationOfAnotherShape) {
  const Phantom ph;
  // A dome of 25 mm radius where the phantom's top is nearly flat: no
  // placement of the phantom fits it, nor does a field of a few mm.
  std::vector<Vec3> points;
  const Vec3 centre(0.030, 0.030, geometry::phantom_mesh_height(ph.params, 0.030, 0.030) - 0.025 + 0.004);
  for (double x = 0.008; x <= 0.052; x += 0.0008)
    for (double y = 0.012; y <= 0.048; y += 0.003) {
      const double dx = x - centre.x(), dy = y - centre.y();
      const double h2 = 0.025 * 0.025 - dx * dx - dy * dy;
      if (h2 > 0) points.emplace_back(x, y, centre.z() + std::sqrt(h2));
    }
  ASSERT_GT(points.size(), 200u);
  expect_refused(points, "another shape");
}

}  // namespace
}  // namespace vfix::reg
