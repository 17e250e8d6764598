// Shared by the curve tests: analytic curves whose answers are known, and
// seeded noise.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "geometry/curve_parametric.hpp"

namespace vfix::geometry::test {

// Unoptimised (sanitizer) builds run the same checks on fewer samples.
#if defined(__OPTIMIZE__)
inline constexpr int kLighten = 1;
#else
inline constexpr int kLighten = 8;
#endif

// An arc of radius r about the origin in the z = 0 plane, from angle 0 to
// `angle`, parametrised by the angle.
class Arc final : public ParametricCurve {
 public:
  Arc(double r, double angle) : r_(r), angle_(angle) {}
  double u_begin() const noexcept override { return 0; }
  double u_end() const noexcept override { return angle_; }
  Vec3 point(double u) const noexcept override { return {r_ * std::cos(u), r_ * std::sin(u), 0}; }
  Vec3 derivative(double u) const noexcept override { return {-r_ * std::sin(u), r_ * std::cos(u), 0}; }
  Vec3 second_derivative(double u) const noexcept override { return {-r_ * std::cos(u), -r_ * std::sin(u), 0}; }
  std::vector<double> breaks() const override { return {0, angle_}; }
  double radius() const { return r_; }

 private:
  double r_, angle_;
};

// A trefoil knot of size ~ `scale`: a closed-looking curve that passes near
// itself, where a coherent closest-point search is easiest to fool.
class Trefoil final : public ParametricCurve {
 public:
  explicit Trefoil(double scale) : k_(scale / 3) {}
  double u_begin() const noexcept override { return 0; }
  double u_end() const noexcept override { return 2 * std::numbers::pi * 0.98; }  // open: ends apart
  Vec3 point(double u) const noexcept override {
    return k_ * Vec3(std::sin(u) + 2 * std::sin(2 * u), std::cos(u) - 2 * std::cos(2 * u), -std::sin(3 * u));
  }
  Vec3 derivative(double u) const noexcept override {
    return k_ * Vec3(std::cos(u) + 4 * std::cos(2 * u), -std::sin(u) + 4 * std::sin(2 * u), -3 * std::cos(3 * u));
  }
  Vec3 second_derivative(double u) const noexcept override {
    return k_ * Vec3(-std::sin(u) - 8 * std::sin(2 * u), -std::cos(u) + 8 * std::cos(2 * u), 9 * std::sin(3 * u));
  }
  std::vector<double> breaks() const override { return {u_begin(), u_end()}; }

 private:
  double k_;
};

struct Rng {
  explicit Rng(uint64_t seed) : engine(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine); }
  double gaussian(double sigma) { return std::normal_distribution<double>(0, sigma)(engine); }
  Vec3 in_box(const Vec3& lo, const Vec3& hi) {
    Vec3 p;
    for (int c = 0; c < 3; ++c) p[c] = uniform(lo[c], hi[c]);
    return p;
  }
  std::mt19937_64 engine;
};

// Noisy samples of an arc: radial (in-plane, perpendicular to the arc)
// noise, so the distance to the true arc is the noise itself.
inline std::vector<Vec3> noisy_arc(double r, double angle, std::size_t n, double sigma, uint64_t seed,
                                   bool isotropic = false) {
  Rng rng(seed);
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = angle * static_cast<double>(i) / static_cast<double>(n - 1);
    const Vec3 radial(std::cos(a), std::sin(a), 0);
    Vec3 p = r * radial;
    if (isotropic) {
      for (int c = 0; c < 3; ++c) p[c] += rng.gaussian(sigma);
    } else {
      p += rng.gaussian(sigma) * radial;
    }
    pts.push_back(p);
  }
  return pts;
}

}  // namespace vfix::geometry::test
