// Point sets with a known registration for the coherent point drift tests
// and benchmark: samples of the phantom's surface (area-weighted, from a
// seed, the same on every platform), the phantom's known deformation, noise.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "geometry/phantom_generator.hpp"
#include "register/cpd.hpp"
#include "sim/deformation.hpp"

namespace vfix::reg::testdata {

// Uniform in [0, 1) from the raw 64-bit output: std::uniform_real_distribution
// is not specified bit for bit across standard libraries.
inline double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

inline double gaussian(std::mt19937_64& g) {
  const double u1 = 1.0 - uniform(g), u2 = uniform(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

inline const geometry::TriangleMesh& phantom_mesh() {
  static const geometry::TriangleMesh mesh = [] {
    geometry::PhantomParams p;
    p.cells_x = p.cells_y = 40;
    return geometry::make_phantom(p);
  }();
  return mesh;
}

// n points on the phantom's surface, area-weighted.
inline Points sample_phantom(Eigen::Index n, uint64_t seed) {
  const auto& mesh = phantom_mesh();
  std::vector<double> cdf;
  cdf.reserve(mesh.triangles.size());
  double total = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    total += 0.5 * (b - a).cross(c - a).norm();
    cdf.push_back(total);
  }
  std::mt19937_64 g(seed);
  Points out(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double pick = uniform(g) * total;
    const auto k = static_cast<size_t>(std::lower_bound(cdf.begin(), cdf.end(), pick) - cdf.begin());
    const auto& t = mesh.triangles[std::min(k, mesh.triangles.size() - 1)];
    double u = uniform(g), v = uniform(g);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    out.row(i) = (a + u * (b - a) + v * (c - a)).transpose();
  }
  return out;
}

inline Points deform(const Points& p, const sim::Deformation& d = sim::Deformation::phantom_default()) {
  Points out(p.rows(), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) out.row(i) = d.apply(p.row(i).transpose()).transpose();
  return out;
}

inline Points add_noise(Points p, double sigma, uint64_t seed) {
  std::mt19937_64 g(seed);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int d = 0; d < 3; ++d) p(i, d) += sigma * gaussian(g);
  return p;
}

inline double rms(const Points& a, const Points& b) {
  return std::sqrt((a - b).rowwise().squaredNorm().mean());
}

}  // namespace vfix::reg::testdata
