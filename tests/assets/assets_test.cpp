// The shipped assets are what their generator makes, and load cleanly.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "geometry/curve_csv.hpp"
#include "geometry/mesh_io.hpp"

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
  for (const char* f : {"phantom.stl", "ablation-path.csv", "ablation-path-digitised.csv"}) {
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
