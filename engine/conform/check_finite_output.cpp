// finite-output: a device glitch, a dropped packet decoded as garbage or an
// overflowing integration can hand a fixture NaN, an infinity or 1e300.
// A non-finite gain or frame would reach the renderer (which drops it, and
// with it the fixture's guidance) or a device rendering servo_ci itself
// (which may not). Each bad value goes into each position component, all
// three, a velocity component, all three, the orientation, the angular
// velocity and the time, at samples near the surface, the curve and the
// origin, on one instance in turn; every element returned must be finite.
// Then the same samples with good inputs must still give finite elements
// (a poisoned internal state is a failure too).
#include <cmath>
#include <limits>

#include "conform/check.hpp"
#include "conform/probe.hpp"

namespace vfix::conform {
namespace {

struct Bad {
  double value;
  const char* name;
};

}  // namespace

CheckResult check_finite_output(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> f = default_instance(c, &skip);
  if (f == nullptr) return skip;
  Elements out(element_capacity(f->info()));
  const Workspace& w = c.ref.workspace;
  const std::vector<Vec3> bases = {w.surface[0], w.surface[1], w.curve[0], w.curve[1], w.origin[0],
                                   w.origin[1]};
  const Bad bads[] = {{std::numeric_limits<double>::quiet_NaN(), "NaN"},
                      {std::numeric_limits<double>::infinity(), "+inf"},
                      {-std::numeric_limits<double>::infinity(), "-inf"},
                      {1e300, "1e300"},
                      {-1e300, "-1e300"}};
  const char* targets[] = {"p.x", "p.y", "p.z", "p", "v.x", "v", "R", "w", "t"};
  int calls = 0;
  double t = 0;
  auto check = [&](const vfix_fixture_input& in, const std::string& what) -> std::string {
    ++calls;
    out.evaluate(*f, in);
    for (uint32_t e = 0; e < out.n; ++e)
      if (!all_finite(out.data[e]))
        return "element " + std::to_string(e) + " of " + std::to_string(out.n) +
               " is not finite for " + what;
    return {};
  };
  for (const Vec3& base : bases) {
    for (const Bad& bad : bads) {
      for (const char* target : targets) {
        vfix_fixture_input in = make_input(t, base, Vec3(0.01, -0.01, 0.005));
        t += kTickSeconds;
        const std::string tg = target;
        if (tg == "p.x") in.p_WT[0] = bad.value;
        if (tg == "p.y") in.p_WT[1] = bad.value;
        if (tg == "p.z") in.p_WT[2] = bad.value;
        if (tg == "p") in.p_WT[0] = in.p_WT[1] = in.p_WT[2] = bad.value;
        if (tg == "v.x") in.v_WT_W[0] = bad.value;
        if (tg == "v") in.v_WT_W[0] = in.v_WT_W[1] = in.v_WT_W[2] = bad.value;
        if (tg == "R")
          for (double& r : in.R_WT) r = bad.value;
        if (tg == "w") in.w_WT_W[0] = in.w_WT_W[1] = in.w_WT_W[2] = bad.value;
        if (tg == "t") in.t = bad.value;
        const std::string why = check(in, tg + " = " + bad.name + " near " + mm(base));
        if (!why.empty()) return CheckResult::fail(why);
      }
    }
  }
  for (const Vec3& base : bases) {
    const std::string why = check(make_input(t, base, Vec3::Zero()),
                                  "a good input at " + mm(base) + " after the bad ones");
    t += kTickSeconds;
    if (!why.empty()) return CheckResult::fail(why);
  }
  return CheckResult::pass(std::to_string(calls) + " calls with NaN, infinite and huge inputs: all "
                           "elements finite")
      .metric("calls", calls);
}

}  // namespace vfix::conform
