// A synthetic silicone phantom and a target path on it, from which the
// assets are generated and against which the curve and mesh code is tested.
//
// The phantom is a block on [0, size_x] x [0, size_y] x [0, h(x, y)] (m): a
// flat bottom at z = 0, vertical sides, and a smooth top height field
//
//   h(x, y) = base_height + sum_k a_k exp(-|(x, y) - c_k|^2 / (2 sigma_k^2)),
//
// triangulated on a regular grid. The mesh is closed, watertight and
// oriented outward (counter-clockwise seen from outside).
//
// [main/modeler]: everything here allocates; bad parameters throw
// std::invalid_argument.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "geometry/mesh.hpp"

namespace vfix::geometry {

struct PhantomBump {
  double x, y;       // m, centre
  double amplitude;  // m, may be negative (a dimple) while h stays positive
  double sigma;      // m, > 0
};

std::vector<PhantomBump> default_phantom_bumps();

struct PhantomParams {
  double size_x = 0.060;      // m
  double size_y = 0.060;      // m
  double base_height = 0.012; // m
  std::vector<PhantomBump> bumps = default_phantom_bumps();
  // Grid cells of the top surface. Triangles: 2 cx cy (top) + 4 (cx + cy)
  // (sides) + 2 (cx + cy) (bottom fan); 60 x 60 gives 7920.
  uint32_t cells_x = 60;
  uint32_t cells_y = 60;
};

// Square grid cells for about `triangles` triangles (at least 2 x 2).
uint32_t phantom_cells_for(std::size_t triangles);

double phantom_height(const PhantomParams& p, double x, double y) noexcept;       // h(x, y), analytic
double phantom_mesh_height(const PhantomParams& p, double x, double y) noexcept;  // of the triangulated top
double phantom_volume(const PhantomParams& p);  // m^3, the integral of h over the footprint, analytic

TriangleMesh make_phantom(const PhantomParams& p);

// Tissue stiffness for palpation: soft silicone with stiffer inclusions (a
// tumour under the top), each an ellipse in the x-y plane.
struct PhantomInclusion {
  double x = 0.030, y = 0.030;                // m, centre (the top's middle, on the S path)
  double radius_x = 0.006, radius_y = 0.004;  // m, semi-axes, > 0
  double stiffness = 1500.0;                  // N/m
};

struct PhantomStiffness {
  double soft = 300.0;  // N/m, everywhere outside the inclusions
  std::vector<PhantomInclusion> inclusions = {PhantomInclusion{}};
};

// One stiffness per triangle of `mesh` (N/m): a triangle facing up (its
// normal's z above 0.5, i.e. the top) whose centroid lies in an inclusion's
// ellipse gets that inclusion's stiffness (the largest where they overlap);
// every other triangle gets `soft`. Throws std::invalid_argument for a
// negative or non-finite stiffness or a non-positive semi-axis.
std::vector<double> phantom_triangle_stiffness(const TriangleMesh& mesh,
                                               const PhantomStiffness& s = {});
// make_phantom, with triangle_stiffness filled by phantom_triangle_stiffness.
TriangleMesh make_annotated_phantom(const PhantomParams& p, const PhantomStiffness& s = {});

// The target path: an S across the top, y = y_center + y_amplitude sin(2 pi tau)
// for x from x_begin to x_end, tau in [0, 1]; z on the surface.
struct PhantomPath {
  std::size_t points = 200;
  double x_begin = 0.008, x_end = 0.052;  // m
  double y_center = 0.030, y_amplitude = 0.014;  // m
  // Heights from the triangulated top (points exactly on the mesh) instead
  // of the analytic height field.
  bool on_mesh = false;
};

// As a Faro-arm digitisation gives it: unevenly spaced along the path and
// with isotropic Gaussian noise. sigma = 0.5 mm per axis puts the RMS
// distance to a fitted curve near the paper's 0.73 mm (sigma * sqrt(2)).
struct PhantomDigitiser {
  double sigma = 0.5e-3;        // m, per axis
  double spacing_jitter = 0.3;  // fraction of the mean spacing, in [0, 1)
  uint64_t seed = 1;            // the same seed gives the same points on every platform
};

std::vector<Vec3> make_phantom_curve(const PhantomParams& p, const PhantomPath& path = {});
std::vector<Vec3> digitise_phantom_curve(const PhantomParams& p, const PhantomPath& path = {},
                                         const PhantomDigitiser& digitiser = {});

}  // namespace vfix::geometry
