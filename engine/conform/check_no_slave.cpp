// no-slave (behaviours only): a scene may have no slave (a master against
// a virtual model, a training set-up); the engine then passes
// VFIX_BEHAVIOR_NO_SLAVE with `slave` and `out.slave` NULL. A behaviour
// that does not declare VFIX_BEHAVIOR_NEEDS_SLAVE must enter and evaluate
// there without touching either (a crash is a FAIL from the runner), and
// give finite outputs: master_f_W, the elements up to master_count, and
// master_count <= master_capacity. Inputs: enter, 512 random ticks (master
// silent one in ten), enter again, two smooth trajectories. A behaviour that
// declares NEEDS_SLAVE SKIPs (the engine refuses to run it without one).
#include "conform/behavior_samples.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {

CheckResult check_no_slave(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> b = default_instance(c, &skip);
  if (b == nullptr) return skip;
  if (needs_slave(*b)) return CheckResult::skip("declares VFIX_BEHAVIOR_NEEDS_SLAVE");
  BehaviorRig rig(b->behavior_info(), c.ref.workspace.origin_probe);
  Rng rng(c.options.seed, "no-slave");
  auto alone = [](BehaviorSample s) {
    s.flags = (s.flags & ~VFIX_BEHAVIOR_SLAVE_SILENT) | VFIX_BEHAVIOR_NO_SLAVE;
    return s;
  };
  std::size_t ticks = 0;
  const std::vector<BehaviorSample> random = random_ticks(c.ref.workspace, rng, 512, 0, true);
  for (std::size_t i = 0; i < random.size(); ++i) {
    const BehaviorSample s = alone(random[i]);
    rig.tick(*b, s, i == 0);
    ++ticks;
    const std::string why = behavior_output_problem(rig);
    if (!why.empty()) return CheckResult::fail(why + " without a slave at " + describe_tick(s));
  }
  double t0 = 0.513;
  const std::vector<Trajectory> trs = smooth_trajectories(c.ref.workspace, rng, 1, 500);
  for (const Trajectory* tr : {&trs.front(), &trs.back()}) {
    for (std::size_t i = 0; i < tr->ticks.size(); ++i) {
      BehaviorSample s = alone(tr->ticks[i]);
      s.t += t0;
      rig.tick(*b, s, i == 0);
      ++ticks;
      const std::string why = behavior_output_problem(rig);
      if (!why.empty())
        return CheckResult::fail(why + " without a slave on " + tr->name + " at " + describe_tick(s));
    }
    t0 += static_cast<double>(tr->ticks.size() + 1) * kTickSeconds;
  }
  return CheckResult::pass(std::to_string(ticks) + " ticks without a slave: every output finite")
      .metric("ticks", static_cast<double>(ticks));
}

}  // namespace vfix::conform
