// continuous: a force step the fixture did not announce is a tap on the
// surgeon's hand, felt as a ridge or a buzz (and, under a stiff grip, a
// source of oscillation). The tool moves at rest (v = 0) in small steps:
// along the straight lines through the surface, across the curve and
// through the origin (kStep), around the closed loops (10 um steps), and on
// random walks from the workspace samples (kStep). Algorithm 1 renders each
// step's elements with a limit too large to saturate. With
//   L = 1.5 * n * max_stiffness * |dp| + 0.01 N
// (n the larger element count of the two steps: each element's spring is
// Lipschitz in max_stiffness; the 1.5 covers a frame turning on a curved
// model, |e|/radius up to one half; 10 mN is below what a hand on a master
// tells apart), each step must keep
//   | |f1| - |f0| |  <= L                         (magnitude)
//   |df across f0|   <= L + sin(15 deg) min(|f0|, |f1|)   (direction)
// so a force may turn by up to 15 degrees in one step (a hand tells force
// directions apart only some tens of degrees apart; a closest-point frame
// turns that fast where it blends the pseudonormal into the distance
// gradient at a facet edge) but not change its size. Steps where the
// element count changes are exempt only for a fixture that declared
// VFIX_FIXTURE_FLAG_ENGAGES. The worst ratio to the bound is reported.
#include <algorithm>
#include <cmath>

#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {
namespace {

constexpr int kWalks = 64;
constexpr int kWalkSteps = 60;
constexpr double kSlack = 1.5;
constexpr double kAbsTolerance = 0.01;  // N
constexpr double kSinTurn = 0.25881904510252074;  // sin(15 degrees)

// The larger of the magnitude and direction ratios to their bounds.
double step_ratio(const Vec3& f0, const Vec3& f1, double lipschitz) {
  const double m0 = f0.norm(), m1 = f1.norm();
  const double magnitude = std::abs(m1 - m0) / lipschitz;
  const Vec3 df = f1 - f0;
  const Vec3 across = m0 > 0 ? Vec3(df - df.dot(f0 / m0) * (f0 / m0)) : df;
  const double direction = across.norm() / (lipschitz + kSinTurn * std::min(m0, m1));
  return std::max(magnitude, direction);
}

}  // namespace

CheckResult check_continuous(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> f = default_instance(c, &skip);
  if (f == nullptr) return skip;
  const vfix_fixture_info info = f->info();
  const bool engages = info.struct_size > offsetof(vfix_fixture_info, flags) &&
                       (info.flags & VFIX_FIXTURE_FLAG_ENGAGES) != 0;

  std::vector<Path> paths = c.ref.workspace.lines;
  paths.insert(paths.end(), c.ref.workspace.loops.begin(), c.ref.workspace.loops.end());
  Rng rng(c.options.seed, "continuous");
  const std::vector<Vec3> starts = c.ref.workspace.all();
  for (int i = 0; i < kWalks; ++i) {
    Path p{"random walk #" + std::to_string(i + 1), {starts[rng.below(starts.size())]}};
    Vec3 dir = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    for (int k = 0; k < kWalkSteps; ++k) {
      dir = (dir + 0.5 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))).normalized();
      p.points.push_back(p.points.back() + kStep * dir);
    }
    paths.push_back(std::move(p));
  }

  Elements prev(element_capacity(info)), now(prev.capacity());
  double worst = 0, worst_df = 0;
  std::string worst_where;
  std::size_t steps = 0, exempt = 0;
  double t = 0;
  for (const Path& path : paths) {
    prev.evaluate(*f, make_input(t, path.points[0], Vec3::Zero()));
    Vec3 f_prev = rendered_force(prev, path.points[0], Vec3::Zero());
    for (std::size_t i = 1; i < path.points.size(); ++i) {
      t += kTickSeconds;
      const Vec3& p = path.points[i];
      now.evaluate(*f, make_input(t, p, Vec3::Zero()));
      const Vec3 f_now = rendered_force(now, p, Vec3::Zero());
      ++steps;
      if (now.n != prev.n && engages) {
        ++exempt;
      } else {
        const double n = std::max({now.n, prev.n, 1u});
        const double dp = (p - path.points[i - 1]).norm();
        const double ratio = step_ratio(f_prev, f_now, kSlack * n * info.max_stiffness * dp + kAbsTolerance);
        if (ratio > worst) {
          worst = ratio;
          worst_df = (f_now - f_prev).norm();
          worst_where = path.name + " at " + mm(p) + " (" + std::to_string(prev.n) + " -> " +
                        std::to_string(now.n) + " elements)";
        }
      }
      std::swap(prev, now);
      f_prev = f_now;
    }
  }
  const std::string figures = "worst ratio " + num(worst) + " of the bound over " +
                              std::to_string(steps) + " steps";
  CheckResult r = worst > 1.0
                      ? CheckResult::fail("the force jumps by " + num(worst_df) + " N in one " +
                                          "step on " + worst_where + ": " + figures +
                                          (engages ? "" : "; a fixture whose force may jump when it "
                                                          "engages declares VFIX_FIXTURE_FLAG_ENGAGES"))
                      : CheckResult::pass(figures + (exempt > 0 ? ", " + std::to_string(exempt) +
                                                                      " engaging steps exempt"
                                                                : std::string()));
  return r.metric("worst_ratio", worst).metric("worst_jump_n", worst_df).metric("steps", static_cast<double>(steps));
}

}  // namespace vfix::conform
