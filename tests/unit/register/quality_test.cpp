// The registration quality report against the failure of issue 20: a
// whole organ model registered to a scan of a 30 % cap of it. The report
// must call a correct registration trustworthy (with coverage ~0.3) and the
// collapse of the model onto the patch (what CPD with separate
// normalisation does) untrustworthy, although the old nearest-point RMS
// "improves" on the collapse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "core/json_writer.hpp"
#include "geometry/shape_generators.hpp"
#include "register/quality.hpp"

namespace vfix::reg {
namespace {

// An organ-like closed surface: an icosphere stretched to a 190 x 150 x 90
// mm ellipsoid with a smooth lobe bump, so no symmetry makes a partial
// registration trivially ambiguous.
geometry::TriangleMesh organ() {
  geometry::TriangleMesh m = geometry::make_icosphere(1.0, 4);
  for (geometry::Vec3& v : m.vertices) {
    const double bump = 1 + 0.15 * std::exp(-((v - geometry::Vec3(0.6, 0.5, 0.6)).squaredNorm()) / 0.2);
    v = geometry::Vec3(0.095 * v.x(), 0.075 * v.y(), 0.045 * v.z()) * bump;
  }
  return m;
}

Points vertices(const geometry::TriangleMesh& m) {
  Points p(static_cast<Eigen::Index>(m.vertices.size()), 3);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = m.vertices[i].transpose();
  return p;
}

double triangle_area(const Points& p, const geometry::Triangle& t) {
  const Vec3 a = p.row(t[0]).transpose(), b = p.row(t[1]).transpose(), c = p.row(t[2]).transpose();
  return 0.5 * (b - a).cross(c - a).norm();
}

Eigen::VectorXd vertex_areas(const Points& p, const geometry::TriangleMesh& m) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(p.rows());
  for (const geometry::Triangle& t : m.triangles) {
    const double s = triangle_area(p, t) / 3;
    for (uint32_t i : t) a[i] += s;
  }
  return a;
}

// Platform-independent uniform and normal draws (std's distributions are
// implementation-defined).
struct Rng {
  std::mt19937_64 g;
  explicit Rng(uint64_t seed) : g(seed) {}
  double uniform() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
  double normal() {
    const double u = std::max(uniform(), 1e-300), v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
  }
};

// The cap {(p - c) . v >= h} holding `share` of the area (by vertex area),
// h found by bisection; returns the cap's vertex mask.
std::vector<bool> cap(const Points& p, const Eigen::VectorXd& area, const Vec3& v, double share) {
  const Vec3 c = p.colwise().mean().transpose();
  double lo = -1, hi = 1;
  for (int it = 0; it < 60; ++it) {
    const double h = (lo + hi) / 2;
    double in = 0;
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      if ((p.row(i).transpose() - c).dot(v) >= h) in += area[i];
    (in / area.sum() > share ? lo : hi) = h;
  }
  std::vector<bool> mask(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) mask[static_cast<std::size_t>(i)] = (p.row(i).transpose() - c).dot(v) >= lo;
  return mask;
}

// n points, area-weighted on the triangles whose three corners are in the
// mask, plus N(0, noise) per axis.
Points scan(const Points& p, const geometry::TriangleMesh& m, const std::vector<bool>& mask, int n,
            double noise, uint64_t seed) {
  std::vector<const geometry::Triangle*> tris;
  std::vector<double> cum;
  double total = 0;
  for (const geometry::Triangle& t : m.triangles)
    if (mask[t[0]] && mask[t[1]] && mask[t[2]]) {
      total += triangle_area(p, t);
      tris.push_back(&t);
      cum.push_back(total);
    }
  Rng rng(seed);
  Points x(n, 3);
  for (int i = 0; i < n; ++i) {
    const double pick = rng.uniform() * total;
    const auto k = static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), pick) - cum.begin());
    const geometry::Triangle& t = *tris[std::min(k, tris.size() - 1)];
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    const Vec3 q = p.row(t[0]).transpose() + a * (p.row(t[1]) - p.row(t[0])).transpose() +
                   b * (p.row(t[2]) - p.row(t[0])).transpose();
    x.row(i) = (q + noise * Vec3(rng.normal(), rng.normal(), rng.normal())).transpose();
  }
  return x;
}

Points apply(const QualityRigid& g, const Points& p) {
  Points out(p.rows(), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) out.row(i) = (g.scale * g.R * p.row(i).transpose() + g.t).transpose();
  return out;
}

bool has(const QualityReport& r, const std::string& code) {
  return std::any_of(r.findings.begin(), r.findings.end(), [&](const Finding& f) { return f.code == code; });
}

std::string codes(const QualityReport& r) { return quality_line(r); }

// The figures behind each case, on stdout, so a run documents itself.
void show(const char* what, const QualityReport& r) {
  std::printf("  %s: %s; naive RMS %.2f -> %.2f mm\n", what, quality_line(r).c_str(),
              r.naive_rms_before * 1e3, r.naive_rms_after * 1e3);
}

class QualityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh = organ();
    model = vertices(mesh);
    area = vertex_areas(model, mesh);
    // The truth: the a-priori model is 10 deg and 8 mm off the organ.
    truth.R = Eigen::AngleAxisd(10 * M_PI / 180, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    truth.t = Vec3(0.005, -0.004, 0.0048);
    organ_now = apply(truth, model);
  }
  QualityInput input(const Points& fixed, const Points& after) const {
    QualityInput in;
    in.fixed = &fixed;
    in.moving_before = &model;
    in.moving_after = &after;
    in.areas = &area;
    in.rigid = truth;
    in.start = {true, true, "converged", ""};
    return in;
  }
  geometry::TriangleMesh mesh;
  Points model, organ_now;
  Eigen::VectorXd area;
  QualityRigid truth;
};

TEST_F(QualityTest, PerfectFullOverlapIsTrustworthyWithFullCoverage) {
  const std::vector<bool> all(static_cast<std::size_t>(model.rows()), true);
  const Points X = scan(organ_now, mesh, all, 6000, 0.0002, 1);
  QualityInput in = input(X, organ_now);
  in.overlap_aware = false;  // plain CPD is fine with full overlap
  const QualityReport r = assess_quality(in);
  show("full overlap", r);
  EXPECT_TRUE(r.trustworthy) << codes(r);
  EXPECT_GT(r.coverage, 0.97);
  EXPECT_LE(r.coverage, 1.0);
  EXPECT_GT(r.fixed_to_moving.inlier_share, 0.97);
  // Point to plane: about the noise, not the ~4 mm vertex spacing.
  EXPECT_LT(r.fixed_to_moving.rms, 0.0008);
  EXPECT_LT(r.moving_to_fixed.rms, 0.0008);
  EXPECT_NEAR(r.max_nonrigid_displacement, 0, 1e-12);
  EXPECT_NEAR(r.nodata_displacement_max, 0, 1e-12);
  EXPECT_NEAR(r.rigid_angle, 10 * M_PI / 180, 1e-9);
  EXPECT_GT(r.max_displacement, 0.008);  // the rigid motion counts as displacement
  EXPECT_EQ(r.unsupported, 0u);
}

TEST_F(QualityTest, CorrectPartialRegistrationReportsItsCoverage) {
  const Vec3 view = Vec3(0.2, 0.3, 1).normalized();
  const std::vector<bool> mask = cap(organ_now, vertex_areas(organ_now, mesh), view, 0.30);
  const Points X = scan(organ_now, mesh, mask, 2000, 0.0002, 2);
  QualityInput in = input(X, organ_now);
  in.overlap_aware = true;
  const QualityReport r = assess_quality(in);
  show("30 % cap, truth", r);
  EXPECT_TRUE(r.trustworthy) << codes(r);
  // A little above 0.30: the coverage band reaches d_c past the cap's edge.
  EXPECT_GT(r.coverage, 0.27) << codes(r);
  EXPECT_LT(r.coverage, 0.37) << codes(r);
  EXPECT_NEAR(r.moved_coverage, r.coverage, 1e-12);
  EXPECT_GT(r.unsupported, static_cast<std::size_t>(model.rows()) / 2);
  EXPECT_NEAR(r.nodata_displacement_max, 0, 1e-12);
  EXPECT_LT(r.fixed_to_moving.rms, 0.0008);
  EXPECT_GT(r.fixed_to_moving.inlier_share, 0.97);

  // The same result from a method that assumes full overlap is not trusted:
  // nothing in its output could show the partial scan did not mislead it.
  in.overlap_aware = false;
  const QualityReport plain = assess_quality(in);
  EXPECT_FALSE(plain.trustworthy);
  EXPECT_TRUE(has(plain, "partial-overlap-unsupported")) << codes(plain);
}

// The placement (10 deg, 8 mm) carries the unscanned 70 % of the model by
// its lever arm. Whether that is trusted depends on how much better the data
// fit it than the a-priori pose: by little (a deformed patch read as a
// motion), placement-unjustified; by far (a real misplacement), nothing.
TEST_F(QualityTest, APlacementTheDataDoNotClearlyPreferIsUnjustified) {
  const Vec3 view = Vec3(0.2, 0.3, 1).normalized();
  const std::vector<bool> mask = cap(organ_now, vertex_areas(organ_now, mesh), view, 0.30);
  const Points X = scan(organ_now, mesh, mask, 2000, 0.0002, 2);
  QualityInput in = input(X, organ_now);
  in.overlap_aware = true;
  const QualityOptions o;  // the defaults: the benchmark's thresholds
  ASSERT_GT(o.placement_ratio, 1.5);
  in.placement_cost_ratio = 1.5;
  const QualityReport weak = assess_quality(in, o);
  show("placement at 1.5 x", weak);
  // The no-data vertices moved by the placement alone: at least the 8 mm offset's share.
  EXPECT_GT(weak.placement_nodata_max, 0.008);
  EXPECT_GT(weak.placement_nodata_rms, 0.004);
  EXPECT_LE(weak.placement_nodata_rms, weak.placement_nodata_max);
  EXPECT_NEAR(weak.nodata_displacement_max, 0, 1e-12) << "the field did nothing: all of it is the placement's";
  EXPECT_FALSE(weak.trustworthy);
  EXPECT_TRUE(has(weak, "placement-unjustified")) << codes(weak);

  in.placement_cost_ratio = 4 * o.placement_ratio;  // the data ask for it
  const QualityReport strong = assess_quality(in, o);
  EXPECT_TRUE(strong.trustworthy) << codes(strong);
  EXPECT_DOUBLE_EQ(strong.placement_nodata_max, weak.placement_nodata_max);
  in.placement_cost_ratio = 0;  // no a-priori candidate was compared: nothing to judge
  EXPECT_TRUE(assess_quality(in, o).trustworthy);

  // The a-priori pose kept: the placement is the identity and moves nothing.
  in.rigid.reset();
  in.moving_after = &model;
  in.placement_cost_ratio = 1;
  const Points Xa = scan(model, mesh, cap(model, area, view, 0.30), 2000, 0.0002, 3);
  in.fixed = &Xa;
  const QualityReport kept = assess_quality(in, o);
  EXPECT_EQ(kept.placement_nodata_max, 0);
  EXPECT_FALSE(has(kept, "placement-unjustified")) << codes(kept);
}

TEST_F(QualityTest, ModelPulledOntoThePatchIsUntrustworthyThoughNaiveRmsFalls) {
  const Vec3 view = Vec3(0.2, 0.3, 1).normalized();
  const std::vector<bool> mask = cap(organ_now, vertex_areas(organ_now, mesh), view, 0.30);
  const Points X = scan(organ_now, mesh, mask, 2000, 0.0002, 3);

  // CPD with separate normalisation at W = 0: the model's centroid onto the
  // patch's, its RMS radius onto the patch's.
  const Vec3 cx = X.colwise().mean().transpose(), cy = organ_now.colwise().mean().transpose();
  const double sx = std::sqrt((X.rowwise() - cx.transpose()).rowwise().squaredNorm().mean());
  const double sy = std::sqrt((organ_now.rowwise() - cy.transpose()).rowwise().squaredNorm().mean());
  Points shrunk(model.rows(), 3);
  for (Eigen::Index i = 0; i < model.rows(); ++i)
    shrunk.row(i) = (cx + (sx / sy) * (organ_now.row(i).transpose() - cy)).transpose();
  // Then the soft field drags each centroid most of the way onto its
  // nearest scan point, as the equal-weight GMM does.
  Points dragged = shrunk;
  for (Eigen::Index i = 0; i < model.rows(); ++i) {
    Eigen::Index best = 0;
    (X.rowwise() - shrunk.row(i)).rowwise().squaredNorm().minCoeff(&best);
    dragged.row(i) = shrunk.row(i) + 0.9 * (X.row(best) - shrunk.row(i));
  }

  const QualityReport correct = assess_quality([&] {
    QualityInput in = input(X, organ_now);
    in.overlap_aware = true;
    return in;
  }());
  for (const Points* after : {&shrunk, &dragged}) {
    // Even with a rigid start that found the truth and a caller that claims
    // the method is overlap-aware, the report's own evidence condemns it.
    QualityInput in = input(X, *after);
    in.overlap_aware = true;
    const QualityReport r = assess_quality(in);
    show(after == &shrunk ? "shrunk onto patch" : "shrunk + dragged", r);
    EXPECT_FALSE(r.trustworthy) << codes(r);
    EXPECT_TRUE(has(r, "moved-without-data")) << codes(r);
    EXPECT_TRUE(has(r, "displacement-unjustified")) << codes(r);
    // Coverage is judged on the placed original: the collapse does not
    // raise it.
    EXPECT_NEAR(r.coverage, correct.coverage, 1e-12);
    EXPECT_GT(r.nodata_displacement_max, 0.02);
    if (after == &shrunk) {
      // No supported vertex stays on the data: no residual, not a perfect one.
      EXPECT_EQ(r.moving_to_fixed.count, 0u);
      EXPECT_NE(quality_line(r).find("none (model->data)"), std::string::npos) << codes(r);
      JsonWriter w;
      w.begin_object();
      write_quality_json(w, "q", r);
      w.end_object();
      EXPECT_NE(w.str().find("\"moving_to_fixed\": {\n      \"rms_mm\": null"), std::string::npos) << w.str();
    }
    // The old figure says the collapse is better than the truth.
    EXPECT_LT(r.naive_rms_after, 0.5 * r.naive_rms_before) << codes(r);
    EXPECT_LT(r.naive_rms_after, 0.5 * correct.naive_rms_after) << codes(r);

    // Without a rigid part (placement = the a-priori pose) and without the
    // overlap claim, it is condemned as well.
    QualityInput bare = input(X, *after);
    bare.rigid.reset();
    bare.start = {};
    const QualityReport b = assess_quality(bare);
    EXPECT_FALSE(b.trustworthy);
    EXPECT_TRUE(has(b, "partial-overlap-unsupported")) << codes(b);
  }
  // The dragged result fits the data (small data->model residual), which is
  // what made the old report look good; the pulled-onto-data finding sees
  // the model crowding onto the patch.
  QualityInput in = input(X, dragged);
  in.overlap_aware = true;
  const QualityReport r = assess_quality(in);
  EXPECT_LT(r.naive_rms_after, 0.006) << codes(r);
  EXPECT_TRUE(has(r, "pulled-onto-data")) << codes(r);

  // A similarity reported as the rigid part (CPD rigid with scale): the
  // scale is taken out of the placement, so the shrink is still seen.
  QualityInput sim = input(X, shrunk);
  // shrunk(y) = cx + s (R y + t - cy) = s R y + (cx - s cy + s t).
  sim.rigid = QualityRigid{truth.R, cx - (sx / sy) * cy + (sx / sy) * truth.t, sx / sy};
  sim.overlap_aware = true;
  const QualityReport s = assess_quality(sim);
  show("similarity as rigid part", s);
  EXPECT_FALSE(s.trustworthy);
  EXPECT_TRUE(has(s, "scale-on-partial")) << codes(s);
  EXPECT_NEAR(s.scale, sx / sy, 1e-12);
}

TEST_F(QualityTest, StartFailureAndIterationLimit) {
  const std::vector<bool> all(static_cast<std::size_t>(model.rows()), true);
  const Points X = scan(organ_now, mesh, all, 3000, 0.0002, 4);
  QualityInput in = input(X, organ_now);
  in.converged = false;
  const QualityReport warn = assess_quality(in);
  EXPECT_TRUE(warn.trustworthy) << codes(warn);  // a warning, not a verdict
  EXPECT_TRUE(has(warn, "not-converged"));

  in.start = {true, false, "ambiguous", "a second minimum costs 1.1 x the best."};
  const QualityReport bad = assess_quality(in);
  EXPECT_FALSE(bad.trustworthy);
  ASSERT_TRUE(has(bad, "rigid-start-failed"));
  const auto f = std::find_if(bad.findings.begin(), bad.findings.end(),
                              [](const Finding& x) { return x.code == "rigid-start-failed"; });
  EXPECT_NE(f->text.find("ambiguous"), std::string::npos) << f->text;
}

TEST_F(QualityTest, WorseFitAndDataOffTheModelAreFlagged) {
  const std::vector<bool> all(static_cast<std::size_t>(model.rows()), true);
  const Points X = scan(organ_now, mesh, all, 3000, 0.0002, 5);
  // A "registration" that inflates the correctly placed model by 8 %.
  const Vec3 c = organ_now.colwise().mean().transpose();
  Points inflated = organ_now;
  for (Eigen::Index i = 0; i < inflated.rows(); ++i)
    inflated.row(i) = (c + 1.08 * (organ_now.row(i).transpose() - c)).transpose();
  const QualityReport r = assess_quality(input(X, inflated));
  EXPECT_FALSE(r.trustworthy);
  EXPECT_TRUE(has(r, "residual-worse")) << codes(r);
  EXPECT_TRUE(has(r, "data-off-model")) << codes(r);
}

TEST_F(QualityTest, JsonAndLineCarryEveryQuantity) {
  const std::vector<bool> all(static_cast<std::size_t>(model.rows()), true);
  const Points X = scan(organ_now, mesh, all, 2000, 0.0002, 6);
  QualityInput in = input(X, organ_now);
  in.converged = false;
  const QualityReport r = assess_quality(in);
  JsonWriter w;
  w.begin_object();
  write_quality_json(w, "quality", r);
  w.end_object();
  const std::string j = w.str();
  for (const char* k : {"coverage_distance_mm", "\"coverage\"", "moved_coverage", "fixed_to_moving",
                        "moving_to_fixed", "p95_mm", "inlier_share", "max_displacement_mm",
                        "max_nonrigid_displacement_mm", "nodata_displacement_max_mm",
                        "nodata_displacement_rms_mm", "naive_rms_after_mm", "\"verdict\": \"trustworthy\"",
                        "\"placement\"", "nodata_max_mm", "nodata_rms_mm",
                        "\"code\": \"not-converged\"", "rigid_start"})
    EXPECT_NE(j.find(k), std::string::npos) << k << "\n" << j;
  const std::string line = quality_line(r);
  EXPECT_NE(line.find("coverage "), std::string::npos) << line;
  EXPECT_NE(line.find("verdict trustworthy [not-converged]"), std::string::npos) << line;
}

TEST(Quality, BadInputIsACallerError) {
  const Points a = Points::Random(10, 3), b = Points::Random(9, 3);
  QualityInput in;
  in.fixed = &a;
  in.moving_before = &a;
  in.moving_after = &b;
  EXPECT_THROW(assess_quality(in), std::invalid_argument);
  in.moving_after = nullptr;
  EXPECT_THROW(assess_quality(in), std::invalid_argument);
  const Eigen::VectorXd area = Eigen::VectorXd::Zero(10);
  in.moving_after = &a;
  in.areas = &area;
  EXPECT_THROW(assess_quality(in), std::invalid_argument);
  in.areas = nullptr;
  Points nan = a;
  nan(3, 1) = std::nan("");
  in.moving_after = &nan;
  EXPECT_THROW(assess_quality(in), std::invalid_argument);
  in.moving_after = &a;
  EXPECT_NO_THROW(assess_quality(in));
}

}  // namespace
}  // namespace vfix::reg
