// continuous, for a behaviour: along smooth inputs a step in what the hand
// feels is a tap, a step in the slave's target a jerk of the instrument
// in tissue. The master and the slave follow the smooth trajectories (at
// most 0.1 mm a tick here; the slave 20 ticks behind, its reading rising
// and falling between 0 and 5 N), entered at each trajectory's first tick.
// From the second tick after enter on, with dp_m and dp_s the master's and
// the slave's steps, n the larger element count of the two ticks, k the
// larger of max_stiffness and the preloaded springs' stiffness, b likewise
// for damping, every tick must keep
//   |d master_f_W|         <= max_master_force                      (B1)
//   |d felt|, same count   <= max_master_force + 1.5 n k (dp_m + dp_s)
//                             + n b max(|v_m|) + 0.01 N             (B2)
//   |d p_des|, both moving <= 2 (dp_m + dp_s) + 0.5 mm              (B3)
//   |d f_des|, both ADMITTANCE <= max_slave_force dt / 0.05 s + 0.01 N (B4)
// (felt: Algorithm 1 on the elements, unsaturated, plus master_f_W;
// moving: SERVO_CP or ADMITTANCE). B1 lets a behaviour switch its extra
// force fully on or off in a tick (a clutch, a contact threshold) but not
// reverse it; B2 adds what the elements can change by (their springs
// Lipschitz as in the fixtures' check, a damper switching in); B3 lets the
// target follow either device at twice its speed plus 0.5 m/s; B4 has
// f_des ramp over at least 50 ms. A mode change exempts p_des (from or to
// NONE) and f_des (into or out of ADMITTANCE); non-finite values are
// finite-output's business. The worst ratio to its bound is reported.
#include <algorithm>
#include <cmath>

#include "conform/behavior_samples.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {
namespace {

constexpr int kWalks = 8;
constexpr int kWalkTicks = 800;
constexpr double kSlack = 1.5;
constexpr double kAbsForce = 0.01;    // N
constexpr double kAbsTarget = 0.5e-3; // m
constexpr double kFdesRamp = 0.05;    // s
constexpr std::size_t kSettle = 2;    // ticks after enter not compared

struct Tick {
  Vec3 master_f = Vec3::Zero(), felt = Vec3::Zero(), p_des = Vec3::Zero();
  Vec3 p_m = Vec3::Zero(), p_s = Vec3::Zero(), v_m = Vec3::Zero();
  uint32_t count = 0, mode = VFIX_CMD_NONE;
  double f_des = 0;
};

Tick record(const BehaviorRig& rig, const BehaviorSample& s) {
  Tick t;
  t.master_f = rig.master_f();
  t.felt = rig.felt_force();
  t.count = std::min(rig.out().master_count, rig.out().master_capacity);
  t.p_m = s.p_m;
  t.p_s = s.p_s;
  t.v_m = s.v_m;
  if (const vfix_device_command* c = rig.slave(); c != nullptr) {
    t.mode = c->mode;
    t.p_des = Vec3(c->p_des_WT[0], c->p_des_WT[1], c->p_des_WT[2]);
    t.f_des = c->f_des;
  }
  return t;
}

bool moving(uint32_t mode) { return mode == VFIX_CMD_SERVO_CP || mode == VFIX_CMD_ADMITTANCE; }

struct Worst {
  double ratio = 0, step = 0;
  std::string what, where;
  void see(double r, double s, const char* w, const std::string& at) {
    if (std::isfinite(r) && r > ratio) {
      ratio = r;
      step = s;
      what = w;
      where = at;
    }
  }
};

}  // namespace

CheckResult check_continuous_behavior(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> b = default_instance(c, &skip);
  if (b == nullptr) return skip;
  const vfix_behavior_info info = b->behavior_info();
  const double k = std::max(info.max_stiffness, kPreloadStiffness);
  const double damping = std::max(info.max_damping, 2.0);
  const double fmax = std::isfinite(info.max_master_force) ? std::max(info.max_master_force, 0.0) : 0.0;
  const double fdes_step = std::max(info.max_slave_force, 0.0) * kTickSeconds / kFdesRamp + kAbsForce;
  BehaviorRig rig(info, c.ref.workspace.origin_probe);
  Rng rng(c.options.seed, "continuous");

  Worst worst;
  std::size_t steps = 0;
  double t0 = 0;
  for (const Trajectory& tr : smooth_trajectories(c.ref.workspace, rng, kWalks, kWalkTicks)) {
    Tick prev;
    for (std::size_t i = 0; i < tr.ticks.size(); ++i) {
      BehaviorSample s = tr.ticks[i];
      s.t += t0;
      rig.tick(*b, s, i == 0);
      const Tick now = record(rig, s);
      if (i >= kSettle) {
        ++steps;
        const std::string at = tr.name + " at tick " + std::to_string(i) + " (master at " + mm(s.p_m) + ")";
        const double dp = (now.p_m - prev.p_m).norm() + (now.p_s - prev.p_s).norm();
        const double dmf = (now.master_f - prev.master_f).norm();
        worst.see(dmf / (fmax * (1 + 1e-9) + 1e-12), dmf, "master_f_W", at);
        if (now.count == prev.count) {
          const double n = std::max(now.count, 1u);
          const double bound = fmax + kSlack * n * k * dp +
                               n * damping * std::max(now.v_m.norm(), prev.v_m.norm()) + kAbsForce;
          const double d = (now.felt - prev.felt).norm();
          worst.see(d / bound, d, "the felt master force", at);
        }
        if (moving(now.mode) && moving(prev.mode)) {
          const double d = (now.p_des - prev.p_des).norm();
          worst.see(d / (2 * dp + kAbsTarget), d * 1e3, "p_des (mm)", at);
        }
        if (now.mode == VFIX_CMD_ADMITTANCE && prev.mode == VFIX_CMD_ADMITTANCE) {
          const double d = std::abs(now.f_des - prev.f_des);
          worst.see(d / fdes_step, d, "f_des", at);
        }
      }
      prev = now;
    }
    t0 += static_cast<double>(tr.ticks.size() + 1) * kTickSeconds;
  }
  const std::string figures = "worst ratio " + num(worst.ratio) + " of the bound over " +
                              std::to_string(steps) + " steps" +
                              (worst.what.empty() ? std::string() : " (" + worst.what + ")");
  CheckResult r = worst.ratio > 1.0
                      ? CheckResult::fail(worst.what + " jumps by " + num(worst.step) + " in one tick on " +
                                          worst.where + ": " + figures)
                      : CheckResult::pass(figures);
  return r.metric("worst_ratio", worst.ratio).metric("worst_jump", worst.step).metric("steps", static_cast<double>(steps));
}

}  // namespace vfix::conform
