#include "geometry/phantom_generator.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace vfix::geometry {
namespace {

void validate(const PhantomParams& p) {
  auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (!positive(p.size_x) || !positive(p.size_y) || !positive(p.base_height)) {
    throw std::invalid_argument("make_phantom: size_x, size_y and base_height must be positive and finite");
  }
  if (p.cells_x < 2 || p.cells_y < 2 || p.cells_x > 4096 || p.cells_y > 4096) {
    throw std::invalid_argument("make_phantom: cells_x and cells_y must be in [2, 4096]");
  }
  for (std::size_t k = 0; k < p.bumps.size(); ++k) {
    const PhantomBump& b = p.bumps[k];
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.amplitude) || !positive(b.sigma)) {
      throw std::invalid_argument("make_phantom: bump " + std::to_string(k) +
                                  " needs a finite centre and amplitude and a positive sigma");
    }
  }
}

// Grid coordinates, computed one way only, so that the mesh and
// phantom_mesh_height() agree to the last bit.
// The far sides are exactly size_x and size_y, not a rounding of them.
double grid_x(const PhantomParams& p, uint32_t i) { return i == p.cells_x ? p.size_x : p.size_x * i / p.cells_x; }
double grid_y(const PhantomParams& p, uint32_t j) { return j == p.cells_y ? p.size_y : p.size_y * j / p.cells_y; }

// Portable across standard libraries (std::normal_distribution is not).
class Noise {
 public:
  explicit Noise(uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

Vec3 on_path(const PhantomParams& p, const PhantomPath& path, double tau) {
  const double x = path.x_begin + (path.x_end - path.x_begin) * tau;
  const double y = path.y_center + path.y_amplitude * std::sin(2 * std::numbers::pi * tau);
  return {x, y, path.on_mesh ? phantom_mesh_height(p, x, y) : phantom_height(p, x, y)};
}

void validate_path(const PhantomParams& p, const PhantomPath& path) {
  validate(p);
  if (path.points < 2) throw std::invalid_argument("make_phantom_curve: needs at least 2 points");
  const double y_lo = path.y_center - std::abs(path.y_amplitude), y_hi = path.y_center + std::abs(path.y_amplitude);
  auto inside = [](double v, double hi) { return v >= 0 && v <= hi; };
  if (!inside(path.x_begin, p.size_x) || !inside(path.x_end, p.size_x) || !inside(y_lo, p.size_y) ||
      !inside(y_hi, p.size_y) || !(path.x_end != path.x_begin)) {
    throw std::invalid_argument("make_phantom_curve: the path must lie on the phantom's top");
  }
}

}  // namespace

std::vector<PhantomBump> default_phantom_bumps() {
  // Placed so the S path climbs over two of them and skirts the others,
  // which gives the fits both curvature and slope to follow.
  return {{0.020, 0.022, 0.0055, 0.0070}, {0.040, 0.039, 0.0045, 0.0080}, {0.044, 0.016, 0.0030, 0.0050},
          {0.015, 0.045, 0.0040, 0.0060}, {0.030, 0.030, 0.0015, 0.0120}};
}

uint32_t phantom_cells_for(std::size_t triangles) {
  // 2 c^2 + 12 c = triangles
  const double c = (-12.0 + std::sqrt(144.0 + 8.0 * static_cast<double>(triangles))) / 4.0;
  return static_cast<uint32_t>(std::clamp(std::lround(c), 2L, 4096L));
}

double phantom_height(const PhantomParams& p, double x, double y) noexcept {
  double h = p.base_height;
  for (const PhantomBump& b : p.bumps) {
    const double dx = x - b.x, dy = y - b.y;
    h += b.amplitude * std::exp(-(dx * dx + dy * dy) / (2 * b.sigma * b.sigma));
  }
  return h;
}

double phantom_mesh_height(const PhantomParams& p, double x, double y) noexcept {
  const double fx_all = std::clamp(x / p.size_x, 0.0, 1.0) * p.cells_x;
  const double fy_all = std::clamp(y / p.size_y, 0.0, 1.0) * p.cells_y;
  const auto i = std::min(static_cast<uint32_t>(fx_all), p.cells_x - 1);
  const auto j = std::min(static_cast<uint32_t>(fy_all), p.cells_y - 1);
  const double x0 = grid_x(p, i), x1 = grid_x(p, i + 1), y0 = grid_y(p, j), y1 = grid_y(p, j + 1);
  const double fx = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
  const double fy = std::clamp((y - y0) / (y1 - y0), 0.0, 1.0);
  const double ha = phantom_height(p, x0, y0), hb = phantom_height(p, x1, y0);
  const double hc = phantom_height(p, x1, y1), hd = phantom_height(p, x0, y1);
  // The cell is split along a-c (see make_phantom).
  return fx >= fy ? ha + fx * (hb - ha) + fy * (hc - hb) : ha + fx * (hc - hd) + fy * (hd - ha);
}

double phantom_volume(const PhantomParams& p) {
  validate(p);
  double v = p.base_height * p.size_x * p.size_y;
  for (const PhantomBump& b : p.bumps) {
    const double s = std::sqrt(2.0) * b.sigma;
    const double ix = std::erf((p.size_x - b.x) / s) - std::erf(-b.x / s);
    const double iy = std::erf((p.size_y - b.y) / s) - std::erf(-b.y / s);
    v += b.amplitude * 0.5 * std::numbers::pi * b.sigma * b.sigma * ix * iy;
  }
  return v;
}

TriangleMesh make_phantom(const PhantomParams& p) {
  validate(p);
  const uint32_t cx = p.cells_x, cy = p.cells_y;
  TriangleMesh m;
  auto top = [&](uint32_t i, uint32_t j) { return j * (cx + 1) + i; };
  m.vertices.reserve(static_cast<std::size_t>(cx + 1) * (cy + 1) + 2 * (cx + cy) + 1);
  for (uint32_t j = 0; j <= cy; ++j) {
    for (uint32_t i = 0; i <= cx; ++i) {
      const double x = grid_x(p, i), y = grid_y(p, j);
      const double h = phantom_height(p, x, y);
      if (!(h > 0)) throw std::invalid_argument("make_phantom: the top surface reaches the bottom (h <= 0)");
      m.vertices.emplace_back(x, y, h);
    }
  }
  m.triangles.reserve(2 * static_cast<std::size_t>(cx) * cy + 6 * static_cast<std::size_t>(cx + cy));
  for (uint32_t j = 0; j < cy; ++j) {
    for (uint32_t i = 0; i < cx; ++i) {
      const uint32_t a = top(i, j), b = top(i + 1, j), c = top(i + 1, j + 1), d = top(i, j + 1);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  }
  // The top's boundary, counter-clockwise seen from above.
  std::vector<uint32_t> rim;
  rim.reserve(2 * (cx + cy));
  for (uint32_t i = 0; i < cx; ++i) rim.push_back(top(i, 0));
  for (uint32_t j = 0; j < cy; ++j) rim.push_back(top(cx, j));
  for (uint32_t i = cx; i > 0; --i) rim.push_back(top(i, cy));
  for (uint32_t j = cy; j > 0; --j) rim.push_back(top(0, j));
  const auto base = static_cast<uint32_t>(m.vertices.size());
  for (uint32_t v : rim) m.vertices.emplace_back(m.vertices[v].x(), m.vertices[v].y(), 0.0);
  const auto centre = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0.5 * p.size_x, 0.5 * p.size_y, 0.0);
  const auto n = static_cast<uint32_t>(rim.size());
  for (uint32_t k = 0; k < n; ++k) {
    const uint32_t k1 = (k + 1) % n;
    const uint32_t T0 = rim[k], T1 = rim[k1], B0 = base + k, B1 = base + k1;
    m.triangles.push_back({B0, B1, T1});  // side, outward
    m.triangles.push_back({B0, T1, T0});
    // The bottom as a fan: it is flat, so its triangles need not be small,
    // and the fan shares the side's vertices exactly (no T-junctions).
    m.triangles.push_back({centre, B1, B0});
  }
  return m;
}

std::vector<double> phantom_triangle_stiffness(const TriangleMesh& mesh, const PhantomStiffness& s) {
  auto stiffness_ok = [](double k) { return k >= 0 && std::isfinite(k); };
  if (!stiffness_ok(s.soft))
    throw std::invalid_argument("phantom_triangle_stiffness: soft must be a non-negative, finite N/m");
  for (std::size_t k = 0; k < s.inclusions.size(); ++k) {
    const PhantomInclusion& c = s.inclusions[k];
    if (!stiffness_ok(c.stiffness) || !(c.radius_x > 0) || !(c.radius_y > 0) ||
        !std::isfinite(c.radius_x) || !std::isfinite(c.radius_y) || !std::isfinite(c.x) ||
        !std::isfinite(c.y)) {
      throw std::invalid_argument("phantom_triangle_stiffness: inclusion " + std::to_string(k) +
                                  " needs a finite centre, positive semi-axes and a "
                                  "non-negative, finite stiffness");
    }
  }
  std::vector<double> out(mesh.triangles.size(), s.soft);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3& a = mesh.vertices.at(mesh.triangles[t][0]);
    const Vec3& b = mesh.vertices.at(mesh.triangles[t][1]);
    const Vec3& c = mesh.vertices.at(mesh.triangles[t][2]);
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 0) || !(n.z() / len > 0.5)) continue;
    const Vec3 g = (a + b + c) / 3.0;
    bool inside = false;
    for (const PhantomInclusion& inc : s.inclusions) {
      const double u = (g.x() - inc.x) / inc.radius_x, v = (g.y() - inc.y) / inc.radius_y;
      if (u * u + v * v > 1.0) continue;
      out[t] = inside ? std::max(out[t], inc.stiffness) : inc.stiffness;
      inside = true;
    }
  }
  return out;
}

TriangleMesh make_annotated_phantom(const PhantomParams& p, const PhantomStiffness& s) {
  TriangleMesh m = make_phantom(p);
  m.triangle_stiffness = phantom_triangle_stiffness(m, s);
  return m;
}

std::vector<Vec3> make_phantom_curve(const PhantomParams& p, const PhantomPath& path) {
  validate_path(p, path);
  std::vector<Vec3> out;
  out.reserve(path.points);
  for (std::size_t i = 0; i < path.points; ++i) {
    out.push_back(on_path(p, path, static_cast<double>(i) / static_cast<double>(path.points - 1)));
  }
  return out;
}

std::vector<Vec3> digitise_phantom_curve(const PhantomParams& p, const PhantomPath& path,
                                         const PhantomDigitiser& digitiser) {
  validate_path(p, path);
  if (!(digitiser.sigma >= 0) || !std::isfinite(digitiser.sigma) || !(digitiser.spacing_jitter >= 0) ||
      !(digitiser.spacing_jitter < 1)) {
    throw std::invalid_argument("digitise_phantom_curve: sigma must be >= 0 and spacing_jitter in [0, 1)");
  }
  Noise noise(digitiser.seed);
  std::vector<Vec3> out;
  out.reserve(path.points);
  const double n1 = static_cast<double>(path.points - 1);
  for (std::size_t i = 0; i < path.points; ++i) {
    // Jitter below one spacing keeps the samples in order along the path.
    double tau = static_cast<double>(i);
    if (i > 0 && i + 1 < path.points) tau += digitiser.spacing_jitter * (noise.uniform() - 0.5);
    const Vec3 q = on_path(p, path, tau / n1);
    Vec3 e;  // one statement per draw: argument order would be unspecified
    for (int c = 0; c < 3; ++c) e[c] = noise.gaussian();
    out.push_back(q + digitiser.sigma * e);
  }
  return out;
}

}  // namespace vfix::geometry
