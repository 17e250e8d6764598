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

// Every sample and path keeps this far from the reference mesh's sharp
// edges (faces meeting at more than kSharpDegrees): there the closest point
// is discontinuous off the surface, and every closest-point fixture's force
// jumps however well it is written (the phantom's base rim and sides).
inline constexpr double kClearance = 4e-3;     // m
inline constexpr double kSharpDegrees = 30.0;  // dihedral angle

struct Workspace {
  std::vector<Vec3> surface;  // m: on the surface's normals, 1 mm inside to 3 mm outside
  std::vector<Vec3> curve;    // m: within 4 mm of the curve
  std::vector<Vec3> origin;   // m: a 10 mm box about the origin probe, where point parameters default
  // W's origin, or, when that is not kClearance + 2 mm clear of sharp edges
  // (its circles' radius), the nearest point of the plane z = 0 on a 1 mm
  // grid that is: the centre of the
  // origin box, circles and lines (the plane through it is the wall's).
  Vec3 origin_probe = Vec3::Zero();
  std::size_t sharp_edges = 0;  // of the reference mesh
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
