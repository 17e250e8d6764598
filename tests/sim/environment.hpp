// The scene a simulated slave touches in these tests: surface models in the
// engine's ModelLibrary, offered to plugins through the engine's Host, as
// `vfix run --model` offers them. [main-thread] only.
#pragma once

#include <vfix/abi.h>

#include <filesystem>
#include <limits>
#include <memory>
#include <string>

namespace vfix::simtest {

inline constexpr double kNoAnnotation = std::numeric_limits<double>::quiet_NaN();

class World {
 public:
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // What a plugin's create() receives; outlives the instances made with it.
  const vfix_host* host() const;

  // A 200 x 200 x 20 mm slab, its top face at z = top_z (m), outward +z.
  // Top triangles with x < 0 are annotated k_left, the others k_right (N/m;
  // kNoAnnotation leaves them to the slave's default stiffness).
  World& add_slab(const std::string& name, double top_z = 0.0, double k_left = kNoAnnotation,
                  double k_right = kNoAnnotation);
  // A mesh file in millimetres (an asset).
  World& load_mm(const std::string& name, const std::filesystem::path& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// assets/phantom-deformed.ply in the source tree.
std::filesystem::path deformed_phantom_path();

}  // namespace vfix::simtest
