// passive: a fixture that returns energy around a loop pumps the
// surgeon's hand; on a real master that is a growing oscillation or a pull
// the hand did not ask for. The tool is moved at 10 mm/s, one 1 kHz tick a
// point, around closed paths: 2 mm circles in the xy, yz and zx planes about
// points 0.5 mm under the surface (in and out of contact), 1 mm off the
// curve and at the origin, and smooth random walks closed by a straight
// return, with the velocity fed as dp/dt. Algorithm 1 renders each tick
// (unsaturated); the work the fixture does on the tool, by the trapezoid
// rule, E = sum 1/2 (f_k + f_k+1) . (p_k+1 - p_k), must stay <= 1 mJ on
// every path (a spring's loop integral is 0, a damper's negative; 1 mJ is
// ten times the sampling error of a 5000 N/m spring crossing a surface at
// these steps). The largest E is reported in joules.
#include "conform/check.hpp"
#include "conform/probe.hpp"

namespace vfix::conform {
namespace {

constexpr double kToleranceJ = 1e-3;

}  // namespace

CheckResult check_passive(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> f = default_instance(c, &skip);
  if (f == nullptr) return skip;
  Elements out(element_capacity(f->info()));
  double worst = -1e300;
  double absorbed = 0;
  std::string worst_path;
  double t = 0;
  std::size_t ticks = 0;
  for (const Path& path : c.ref.workspace.loops) {
    const auto& pts = path.points;
    if (pts.size() < 3) continue;
    double energy = 0;
    Vec3 f_prev = Vec3::Zero();
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const Vec3 v = (k == 0 ? pts[1] - pts[0] : pts[k] - pts[k - 1]) / kTickSeconds;
      out.evaluate(*f, make_input(t, pts[k], v));
      t += kTickSeconds;
      ++ticks;
      const Vec3 force = rendered_force(out, pts[k], v);
      if (k > 0) energy += 0.5 * (f_prev + force).dot(pts[k] - pts[k - 1]);
      f_prev = force;
    }
    if (energy < 0) absorbed -= energy;
    if (energy > worst) {
      worst = energy;
      worst_path = path.name;
    }
  }
  const std::string figures = "most energy returned " + num(worst) + " J (" + worst_path + "), " +
                              num(absorbed) + " J absorbed over " +
                              std::to_string(c.ref.workspace.loops.size()) + " closed paths";
  CheckResult r = worst > kToleranceJ
                      ? CheckResult::fail("the fixture returns " + num(worst) + " J around " +
                                          worst_path + " (tolerance " + num(kToleranceJ) + " J); " +
                                          figures)
                      : CheckResult::pass(figures);
  return r.metric("energy_j", worst).metric("absorbed_j", absorbed).metric("ticks", static_cast<double>(ticks));
}

}  // namespace vfix::conform
