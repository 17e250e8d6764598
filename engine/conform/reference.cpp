#include "conform/reference.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "conform/rng.hpp"
#include "model/model.hpp"
#include "plugin/search_path.hpp"

namespace vfix::conform {
namespace {

constexpr int kSurfaceSamples = 192;
constexpr int kCurveSamples = 96;
constexpr int kOriginSamples = 48;

Vec3 random_unit(Rng& rng) {
  for (;;) {
    const Vec3 v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double n = v.norm();
    if (n > 1e-3 && n <= 1.0) return v / n;
  }
}

// Any unit vector perpendicular to `t`.
Vec3 perpendicular(const Vec3& t) {
  const Vec3 helper = std::abs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return t.cross(helper).normalized();
}

// The mesh's edges whose two faces meet at more than kSharpDegrees (and
// its boundary edges), as segments.
class SharpEdges {
 public:
  explicit SharpEdges(const geometry::ClosestMesh& mesh) {
    const auto& v = mesh.vertices();
    const auto& t = mesh.triangles();
    std::unordered_map<uint64_t, std::vector<Vec3>> faces;  // edge -> normals
    for (const auto& tri : t) {
      const Vec3 n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).normalized();
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = tri[static_cast<std::size_t>(k)], b = tri[static_cast<std::size_t>((k + 1) % 3)];
        faces[(static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b)].push_back(n);
      }
    }
    const double cos_sharp = std::cos(kSharpDegrees * std::numbers::pi / 180.0);
    for (const auto& [key, normals] : faces) {
      const bool sharp = normals.size() != 2 || normals[0].dot(normals[1]) < cos_sharp;
      if (sharp) segments_.emplace_back(v[key >> 32], v[key & 0xffffffffu]);
    }
  }
  std::size_t size() const { return segments_.size(); }
  bool clear(const Vec3& p, double radius) const {
    for (const auto& [a, b] : segments_) {
      const Vec3 ab = b - a;
      const double len2 = ab.squaredNorm();
      const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      if ((a + s * ab - p).squaredNorm() < radius * radius) return false;
    }
    return true;
  }

 private:
  std::vector<std::pair<Vec3, Vec3>> segments_;
};

struct SurfaceSample {
  Vec3 point;   // on the surface
  Vec3 normal;  // the triangle's, outward
};

std::vector<SurfaceSample> sample_surface(const geometry::ClosestMesh& mesh, const SharpEdges& sharp,
                                          int count, Rng& rng) {
  const auto& v = mesh.vertices();
  const auto& t = mesh.triangles();
  std::vector<double> cumulative(t.size());
  double total = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    total += 0.5 * (v[t[i][1]] - v[t[i][0]]).cross(v[t[i][2]] - v[t[i][0]]).norm();
    cumulative[i] = total;
  }
  std::vector<SurfaceSample> out;
  // Clear of sharp edges while that finds samples; a mesh that is all
  // edges (a small box) is then sampled anyway.
  for (int tries = 0; static_cast<int>(out.size()) < count; ++tries) {
    const bool filter = tries < 50 * count;
    const double a = rng.uniform(0, total);
    const std::size_t i = static_cast<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), a) - cumulative.begin());
    if (i >= t.size()) continue;
    const Vec3& A = v[t[i][0]];
    const Vec3& B = v[t[i][1]];
    const Vec3& C = v[t[i][2]];
    const Vec3 n = (B - A).cross(C - A);
    if (!(n.norm() > 0)) continue;
    const double r1 = std::sqrt(rng.uniform());
    const double r2 = rng.uniform();
    const Vec3 p = (1 - r1) * A + r1 * (1 - r2) * B + r1 * r2 * C;
    if (!filter || sharp.clear(p, kClearance)) out.push_back({p, n.normalized()});
  }
  return out;
}

Path circle(std::string name, const Vec3& centre, const Vec3& u, const Vec3& w, double radius) {
  Path p{std::move(name), {}};
  const double step = kSlowSpeed * kTickSeconds;
  const int n = static_cast<int>(std::ceil(2 * std::numbers::pi * radius / step));
  for (int k = 0; k <= n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    p.points.push_back(centre + radius * (std::cos(a) * u + std::sin(a) * w));
  }
  p.points.back() = p.points.front();
  return p;
}

// A smooth random walk of `steps` ticks, then straight back to the start.
Path closed_walk(std::string name, const Vec3& start, int steps, Rng& rng) {
  Path p{std::move(name), {start}};
  const double step = kSlowSpeed * kTickSeconds;
  Vec3 dir = random_unit(rng);
  Vec3 x = start;
  for (int k = 0; k < steps; ++k) {
    dir = (dir + 0.2 * random_unit(rng)).normalized();
    x += step * dir;
    p.points.push_back(x);
  }
  const Vec3 back = start - x;
  const int n = static_cast<int>(std::ceil(back.norm() / step));
  for (int k = 1; k <= n; ++k) p.points.push_back(x + back * (static_cast<double>(k) / n));
  p.points.back() = start;
  return p;
}

Workspace sample_workspace(const model::Model& surface, const model::Model& curve, uint64_t seed) {
  Workspace w;
  Rng rng(seed, "workspace");
  const geometry::ClosestMesh& mesh = *surface.surface_now()->mesh;
  const SharpEdges sharp(mesh);
  w.sharp_edges = sharp.size();
  const std::vector<SurfaceSample> s = sample_surface(mesh, sharp, kSurfaceSamples, rng);
  for (const SurfaceSample& q : s) w.surface.push_back(q.point + rng.uniform(-1e-3, 3e-3) * q.normal);

  const geometry::Curve& c = curve.curve_now()->curve;
  std::vector<std::pair<Vec3, Vec3>> curve_points;  // point, tangent
  for (int tries = 0; static_cast<int>(w.curve.size()) < kCurveSamples; ++tries) {
    const double arc = rng.uniform(0, c.length());
    if (tries < 50 * kCurveSamples && !sharp.clear(c.point(arc), kClearance)) continue;
    const Vec3 t = c.tangent(arc);
    const Vec3 u = perpendicular(t);
    const Vec3 v = t.cross(u);
    const double a = rng.uniform(0, 2 * std::numbers::pi);
    const double r = rng.uniform(0, 4e-3);
    w.curve.push_back(c.point(arc) + r * (std::cos(a) * u + std::sin(a) * v));
    curve_points.emplace_back(c.point(arc), t);
  }
  // The origin probe: the nearest grid point of z = 0 clear of sharp edges.
  std::vector<Vec3> grid;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) grid.emplace_back(i * 1e-3, j * 1e-3, 0.0);
  std::stable_sort(grid.begin(), grid.end(),
                   [](const Vec3& a, const Vec3& b) { return a.squaredNorm() < b.squaredNorm(); });
  for (const Vec3& q : grid)
    if (sharp.clear(q, kClearance + 2e-3)) {
      w.origin_probe = q;
      break;
    }
  const Vec3 o = w.origin_probe;
  for (int tries = 0; static_cast<int>(w.origin.size()) < kOriginSamples && tries < 100 * kOriginSamples;
       ++tries) {
    const Vec3 q = o + Vec3(rng.uniform(-5e-3, 5e-3), rng.uniform(-5e-3, 5e-3), rng.uniform(-5e-3, 5e-3));
    if (sharp.clear(q, kClearance)) w.origin.push_back(q);
  }
  if (w.origin.empty()) w.origin.push_back(o);

  // Circles of 2 mm in the three planes of W: about points 0.5 mm under
  // the surface (in and out of contact), 1 mm off the curve (inside a
  // capture radius), and the origin.
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  const std::pair<Vec3, Vec3> planes[3] = {{X, Y}, {Y, Z}, {Z, X}};
  const char* plane_names[3] = {"xy", "yz", "zx"};
  // Paths reach 2-3 mm from where they start: their centres and starts
  // keep that much more clearance (the first samples that do, else the
  // first samples).
  auto pick = [&](std::size_t count, std::size_t size, double reach, auto point_of) {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < size && out.size() < count; ++i)
      if (sharp.clear(point_of(i), kClearance + reach)) out.push_back(i);
    for (std::size_t i = 0; out.size() < count && i < size; ++i) out.push_back(i);
    return out;
  };
  std::vector<std::pair<std::string, Vec3>> centres;
  int label = 0;
  for (std::size_t i : pick(3, s.size(), 2.5e-3, [&](std::size_t k) { return s[k].point; }))
    centres.emplace_back("surface #" + std::to_string(label++), s[i].point - 0.5e-3 * s[i].normal);
  label = 0;
  for (std::size_t i : pick(3, curve_points.size(), 3e-3, [&](std::size_t k) { return curve_points[k].first; })) {
    const auto& [p, t] = curve_points[i];
    centres.emplace_back("curve #" + std::to_string(label++), p + 1e-3 * perpendicular(t));
  }
  centres.emplace_back("origin", o);
  for (const auto& [name, centre] : centres)
    for (int k = 0; k < 3; ++k)
      w.loops.push_back(circle(std::string("circle ") + plane_names[k] + " at " + name, centre,
                               planes[k].first, planes[k].second, 2e-3));
  auto line = [&](std::string name, const Vec3& mid, const Vec3& dir) {
    Path p{std::move(name), {}};
    const int n = static_cast<int>(std::ceil(3e-3 / kStep));
    for (int k = 0; k <= n; ++k) p.points.push_back(mid + dir * (-1.5e-3 + 3e-3 * k / n));
    w.lines.push_back(std::move(p));
  };
  for (int i = 0; i < 8; ++i)
    line("across the surface at #" + std::to_string(i), s[static_cast<std::size_t>(i)].point,
         s[static_cast<std::size_t>(i)].normal);
  for (int i = 0; i < 4; ++i) {
    const auto& [p, t] = curve_points[static_cast<std::size_t>(i)];
    line("across the curve at #" + std::to_string(i), p, perpendicular(t));
  }
  line("along x through the origin", o, X);
  line("along y through the origin", o, Y);
  line("along z through the origin", o, Z);
  const auto sw = pick(2, w.surface.size(), 3e-3, [&](std::size_t k) { return w.surface[k]; });
  const auto cw = pick(1, w.curve.size(), 3e-3, [&](std::size_t k) { return w.curve[k]; });
  const Vec3 starts[4] = {w.surface[sw[0]], w.surface[sw[1]], w.curve[cw[0]], o};
  for (int i = 0; i < 4; ++i)
    w.loops.push_back(closed_walk("closed walk #" + std::to_string(i), starts[i], 300, rng));
  return w;
}

}  // namespace

std::vector<Vec3> Workspace::all() const {
  std::vector<Vec3> out = surface;
  out.insert(out.end(), curve.begin(), curve.end());
  out.insert(out.end(), origin.begin(), origin.end());
  return out;
}

std::filesystem::path default_mesh_file() { return plugin::asset_dir() / "phantom.stl"; }
std::filesystem::path default_curve_file() { return plugin::asset_dir() / "ablation-path.csv"; }

std::unique_ptr<Reference> load_reference(const std::filesystem::path& mesh_file,
                                          const std::filesystem::path& curve_file, uint64_t seed,
                                          std::string* error) {
  auto ref = std::make_unique<Reference>();
  ref->mesh_file = mesh_file;
  ref->curve_file = curve_file;
  model::SurfaceSource s;
  s.path = mesh_file;
  const model::Model* surface = ref->models.load_surface(kSurfaceName, s, error);
  if (surface == nullptr) return nullptr;
  model::CurveSource c;
  c.path = curve_file;
  c.on_surface = kSurfaceName;
  const model::Model* curve = ref->models.load_curve(kCurveName, c, error);
  if (curve == nullptr) return nullptr;
  ref->workspace = sample_workspace(*surface, *curve, seed);
  return ref;
}

}  // namespace vfix::conform
