// The shipped assets are what their generator makes, and load cleanly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "geometry/curve_csv.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/phantom_generator.hpp"
#include "sim/deformation.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vfix::geometry;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Assets, ShippedFilesAreWhatTheGeneratorMakes) {
  const fs::path out = fs::temp_directory_path() / ("vfix-assets-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = std::string(VFIX_MAKE_ASSETS) + " " + out.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* f :
       {"phantom.stl", "phantom-deformed.ply", "ablation-path.csv", "ablation-path-digitised.csv"}) {
    EXPECT_EQ(slurp(out / f), slurp(fs::path(VFIX_ASSETS_DIR) / f))
        << f << " differs from its generator: run vfix_make_assets assets/ and commit";
  }
  fs::remove_all(out);
}

TEST(Assets, PhantomIsAClosedSixtyMillimetreMesh) {
  LoadOptions o;
  o.metres_per_unit = 1e-3;
  o.units_given = true;
  MeshLoadError e;
  const auto m = load_mesh(fs::path(VFIX_ASSETS_DIR) / "phantom.stl", o, &e);
  ASSERT_TRUE(m) << e.text();
  EXPECT_TRUE(m->report.closed);
  Eigen::Vector3d lo = m->mesh.vertices.front(), hi = lo;
  for (const auto& v : m->mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_NEAR(hi.x() - lo.x(), 0.060, 1e-9);
  EXPECT_NEAR(hi.y() - lo.y(), 0.060, 1e-9);
  EXPECT_GT(hi.z() - lo.z(), 0.012);
  EXPECT_LT(hi.z() - lo.z(), 0.025);
}

// The ground truth: the shipped deformed phantom is the a-priori annotated
// phantom mapped by the known deformation, vertex for vertex, with the same
// triangles and per-face stiffness.
TEST(Assets, DeformedPhantomIsTheAPrioriPhantomMappedByTheDeformation) {
  LoadOptions o;
  o.metres_per_unit = 1e-3;
  o.units_given = true;
  o.clean = false;  // vertex i must stay vertex i
  MeshLoadError e;
  const auto m = load_mesh(fs::path(VFIX_ASSETS_DIR) / "phantom-deformed.ply", o, &e);
  ASSERT_TRUE(m) << e.text();
  const TriangleMesh prior = make_annotated_phantom(PhantomParams{});
  const vfix::sim::Deformation truth = vfix::sim::Deformation::phantom_default();
  ASSERT_EQ(m->mesh.vertices.size(), prior.vertices.size());
  ASSERT_EQ(m->mesh.triangles, prior.triangles);
  ASSERT_EQ(m->mesh.triangle_stiffness, prior.triangle_stiffness);
  double worst = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < prior.vertices.size(); ++i) {
    worst = std::max(worst, (m->mesh.vertices[i] - truth.apply(prior.vertices[i])).norm());
    moved = std::max(moved, (m->mesh.vertices[i] - prior.vertices[i]).norm());
  }
  // Doubles in mm: only the mm <-> m scaling rounds.
  EXPECT_LT(worst, 1e-15);
  EXPECT_GT(moved, 0.002);  // and it is deformed, not the phantom again
  // Two stiffness regions, for palpation.
  const auto [lo, hi] = std::minmax_element(prior.triangle_stiffness.begin(),
                                            prior.triangle_stiffness.end());
  EXPECT_LT(*lo, *hi);
  // It loads clean as a model would load it: closed, as the phantom is.
  o.clean = true;
  const auto c = load_mesh(fs::path(VFIX_ASSETS_DIR) / "phantom-deformed.ply", o, &e);
  ASSERT_TRUE(c) << e.text();
  EXPECT_TRUE(c->report.closed);
}

TEST(Assets, CurvesReadInMillimetres) {
  const CurvePoints c = read_curve_csv(std::string(VFIX_ASSETS_DIR) + "/ablation-path.csv");
  ASSERT_GE(c.points.size(), 100u);
  for (const auto& p : c.points) {
    EXPECT_GE(p.x(), 0.0);
    EXPECT_LE(p.x(), 0.060);
  }
  const CurvePoints d =
      read_curve_csv(std::string(VFIX_ASSETS_DIR) + "/ablation-path-digitised.csv");
  EXPECT_GE(d.points.size(), 100u);
}

}  // namespace
