// finite-output, for a behaviour: the engine refuses a non-finite output
// (the master then gets no extra force, the slave holds), so a behaviour
// that produces one loses its guidance on that tick. Over random valid
// ticks (master and slave in the workspace, slave readings of 0..5 N,
// silent flags; entered at the first and every 128th) and along the smooth
// trajectories: master_f_W finite, every element up to master_count
// finite, master_count <= master_capacity, and the slave command's mode
// NONE, SERVO_CP or ADMITTANCE with every field of that mode finite (an
// admittance n_d unit or zero, its gain >= 0). Without a slave: no-slave.
#include <cmath>

#include "conform/behavior_samples.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {
namespace {

constexpr std::size_t kRandomTicks = 2048;
constexpr std::size_t kReenterEvery = 128;

}  // namespace

CheckResult check_finite_output_behavior(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> b = default_instance(c, &skip);
  if (b == nullptr) return skip;
  BehaviorRig rig(b->behavior_info(), c.ref.workspace.origin_probe);
  Rng rng(c.options.seed, "finite-output");
  std::size_t ticks = 0;
  const std::vector<BehaviorSample> random = random_ticks(c.ref.workspace, rng, kRandomTicks, 0, true);
  for (std::size_t i = 0; i < random.size(); ++i) {
    rig.tick(*b, random[i], i % kReenterEvery == 0);
    ++ticks;
    const std::string why = behavior_output_problem(rig);
    if (!why.empty())
      return CheckResult::fail(why + " at random tick #" + std::to_string(i + 1) + " (" +
                               describe_tick(random[i]) + ")");
  }
  double t0 = static_cast<double>(kRandomTicks) * kTickSeconds;
  for (const Trajectory& tr : smooth_trajectories(c.ref.workspace, rng, 4, 500)) {
    for (std::size_t i = 0; i < tr.ticks.size(); ++i) {
      BehaviorSample s = tr.ticks[i];
      s.t += t0;
      rig.tick(*b, s, i == 0);
      ++ticks;
      const std::string why = behavior_output_problem(rig);
      if (!why.empty())
        return CheckResult::fail(why + " on " + tr.name + " at tick " + std::to_string(i) + " (" +
                                 describe_tick(s) + ")");
    }
    t0 += static_cast<double>(tr.ticks.size() + 1) * kTickSeconds;
  }
  return CheckResult::pass(std::to_string(ticks) +
                           " ticks (random, silent, smooth): every output finite and valid")
      .metric("ticks", static_cast<double>(ticks));
}

}  // namespace vfix::conform
