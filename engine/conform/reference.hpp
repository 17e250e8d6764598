// The reference scene every check runs in: the phantom surface and the
// ablation curve on it (or the --mesh / --curve given), as the models that
// every MODEL and CURVE parameter is bound to, and the workspace of tool
// positions near them where surface and curve fixtures are active.
// [main-thread] Built once in the parent before any child is forked.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "model/model_library.hpp"

namespace vfix::conform {

using Vec3 = Eigen::Vector3d;

inline constexpr const char* kSurfaceName = "reference_surface";
inline constexpr const char* kCurveName = "reference_curve";

// Where the haptic loop would take the tool: 1 kHz, 10 mm/s.
inline constexpr double kTickSeconds = 1e-3;
inline constexpr double kSlowSpeed = 10e-3;  // m/s
// The step of the continuity walks and lines.
inline constexpr double kStep = 20e-6;  // m

// A path the tool follows one tick per point; closed ones end where they
// began.
struct Path {
  std::string name;          // "circle xy at surface #2", "closed walk #1"
  std::vector<Vec3> points;  // m
};

struct Workspace {
  std::vector<Vec3> surface;  // m: on the surface's normals, 1 mm inside to 3 mm outside
  std::vector<Vec3> curve;    // m: within 4 mm of the curve
  std::vector<Vec3> origin;   // m: a 10 mm box about W's origin, where point parameters default
  std::vector<Path> loops;    // closed paths at kSlowSpeed near the surface, the curve, the origin
  // Straight 3 mm segments in kStep steps through the surface along its
  // normal, across the curve, and along each axis through the origin.
  std::vector<Path> lines;

  // surface, then curve, then origin.
  std::vector<Vec3> all() const;
};

struct Reference {
  std::filesystem::path mesh_file, curve_file;
  model::ModelLibrary models;  // kSurfaceName, kCurveName
  Workspace workspace;
};

// The shipped phantom and curve (plugin::asset_dir()), millimetres.
std::filesystem::path default_mesh_file();
std::filesystem::path default_curve_file();

// Loads the mesh and the curve (mm, the curve projected on the mesh) and
// samples the workspace from `seed`. Null with a message naming the file.
std::unique_ptr<Reference> load_reference(const std::filesystem::path& mesh_file,
                                          const std::filesystem::path& curve_file, uint64_t seed,
                                          std::string* error);

}  // namespace vfix::conform
