// Writes the small silicone-like phantom and its target curve, the assets
// the example scripts use, and the "real" phantom the simulated slave
// touches: the annotated phantom moved by the known deformation
// (engine/sim/deformation.hpp), so the ground truth of registration is known. Deterministic: the same build writes the same
// bytes, and a test compares them with the files shipped in assets/.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/curve_csv.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/phantom_generator.hpp"
#include "sim/deformation.hpp"

namespace {

using vfix::geometry::Vec3;

bool write_csv_mm(const std::filesystem::path& path, const std::vector<Vec3>& points,
                  const char* what) {
  std::ofstream out(path, std::ios::binary);
  out << "# " << what << "\n"
      << vfix::geometry::format_curve_csv(points, vfix::geometry::kMillimetres);
  out.close();
  if (!out) {
    std::fprintf(stderr, "vfix_make_assets: cannot write %s\n", path.c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vfix_make_assets OUTPUT_DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);

  const vfix::geometry::PhantomParams params;  // 60 x 60 mm, smooth bumps
  vfix::geometry::PhantomPath path;
  path.on_mesh = true;  // exactly on the triangulated surface the fixtures see

  std::string error;
  if (!vfix::geometry::write_mesh(dir / "phantom.stl", vfix::geometry::make_phantom(params), 1e-3,
                                  &error)) {
    std::fprintf(stderr, "vfix_make_assets: %s\n", error.c_str());
    return 1;
  }
  // Every vertex mapped, the triangles and their stiffness kept: vertex i of
  // the deformed mesh is D(vertex i) of the a-priori one.
  vfix::geometry::TriangleMesh deformed = vfix::geometry::make_annotated_phantom(params);
  const vfix::sim::Deformation truth = vfix::sim::Deformation::phantom_default();
  for (Vec3& v : deformed.vertices) v = truth.apply(v);
  if (!vfix::geometry::write_mesh(dir / "phantom-deformed.ply", deformed, 1e-3, &error)) {
    std::fprintf(stderr, "vfix_make_assets: %s\n", error.c_str());
    return 1;
  }
  if (!write_csv_mm(dir / "ablation-path.csv", vfix::geometry::make_phantom_curve(params, path),
                    "target curve on the phantom's surface") ||
      !write_csv_mm(dir / "ablation-path-digitised.csv",
                    vfix::geometry::digitise_phantom_curve(params, path),
                    "the target curve as a digitiser gives it (0.5 mm noise per axis)")) {
    return 1;
  }
  std::printf(
      "wrote phantom.stl, phantom-deformed.ply, ablation-path.csv, ablation-path-digitised.csv "
      "to %s\n",
              dir.c_str());
  return 0;
}
