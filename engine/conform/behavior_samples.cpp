#include "conform/behavior_samples.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "conform/rng.hpp"

namespace vfix::conform {
namespace {

Vec3 direction(Rng& rng) {
  for (;;) {
    const Vec3 d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double n = d.norm();
    if (n > 1e-3 && n <= 1) return d / n;
  }
}

// The slave's reading at tick k of a trajectory: 0..5 N, smooth.
Vec3 reading(std::size_t k, double phase) {
  const double t = static_cast<double>(k) * kTickSeconds;
  const double size = 0.5 * kMaxSlaveReading * (1 - std::cos(2 * std::numbers::pi * t / 0.8));
  const double a = phase + 2 * std::numbers::pi * t / 2.0;
  return size * Vec3(0.6 * std::cos(a), 0.6 * std::sin(a), -0.8);
}

Trajectory follow(std::string name, const std::vector<Vec3>& master, const Vec3& offset,
                  double phase) {
  constexpr std::size_t kLag = 20;
  Trajectory tr{std::move(name), {}};
  tr.ticks.reserve(master.size());
  for (std::size_t k = 0; k < master.size(); ++k) {
    BehaviorSample s;
    s.t = static_cast<double>(k) * kTickSeconds;
    s.p_m = master[k];
    s.v_m = k > 0 ? Vec3((master[k] - master[k - 1]) / kTickSeconds) : Vec3::Zero();
    const std::size_t j = k > kLag ? k - kLag : 0;
    s.p_s = master[j] + offset;
    s.v_s = j > 0 && k > kLag ? Vec3((master[j] - master[j - 1]) / kTickSeconds) : Vec3::Zero();
    s.f_s = reading(k, phase);
    s.preload = kMaxPreload;
    tr.ticks.push_back(s);
  }
  return tr;
}

}  // namespace

std::vector<BehaviorSample> random_ticks(const Workspace& w, Rng& rng, std::size_t n, double t0,
                                         bool silent) {
  const std::vector<Vec3> all = w.all();
  std::vector<BehaviorSample> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    BehaviorSample s;
    s.t = t0 + static_cast<double>(i) * kTickSeconds;
    s.p_m = all[rng.below(all.size())];
    s.v_m = rng.uniform(0, 0.1) * direction(rng);
    s.p_s = s.p_m + rng.uniform(0, 2e-3) * direction(rng);
    s.v_s = rng.uniform(0, 0.1) * direction(rng);
    s.f_s = rng.uniform(0, kMaxSlaveReading) * direction(rng);
    s.preload = static_cast<uint32_t>(rng.below(kMaxPreload + 1));
    if (silent) {
      const uint64_t r = rng.below(10);
      if (r == 0) s.flags |= VFIX_BEHAVIOR_MASTER_SILENT;
      if (r == 1) s.flags |= VFIX_BEHAVIOR_SLAVE_SILENT;
    }
    out.push_back(s);
  }
  return out;
}

std::vector<Trajectory> smooth_trajectories(const Workspace& w, Rng& rng, int walks,
                                            int walk_ticks) {
  std::vector<Trajectory> out;
  for (const Path& path : w.loops)
    out.push_back(follow(path.name, path.points, 0.5e-3 * direction(rng), rng.uniform(0, 6.28)));
  const std::vector<Vec3> starts = w.all();
  for (int i = 0; i < walks; ++i) {
    std::vector<Vec3> pts{starts[rng.below(starts.size())]};
    Vec3 dir = direction(rng);
    double speed = rng.uniform(0, 0.1);
    for (int k = 1; k < walk_ticks; ++k) {
      dir = (dir + 0.05 * direction(rng)).normalized();
      speed = std::clamp(speed + rng.uniform(-0.002, 0.002), 0.0, 0.1);
      pts.push_back(pts.back() + speed * kTickSeconds * dir);
    }
    out.push_back(follow("smooth walk #" + std::to_string(i + 1), pts, 0.5e-3 * direction(rng),
                         rng.uniform(0, 6.28)));
  }
  return out;
}

}  // namespace vfix::conform
