// deterministic, for a behaviour: the same hands on the same robot must
// give the same commands, and a recording must replay. Two fresh instances
// with the defaults, created together, each fed the same sequence in turn:
// enter, 512 random ticks (silent flags included), enter again, then two
// smooth trajectories each begun with an enter. Every tick's whole output
// (count, elements, master_f_W, flags, slave command) must be bitwise
// equal. A wall clock, a random source or state shared between instances
// (a static counter) fails here.
#include "conform/behavior_samples.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {

CheckResult check_deterministic_behavior(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> a = default_instance(c, &skip);
  if (a == nullptr) return skip;
  std::unique_ptr<Instance> b = default_instance(c, &skip);
  if (b == nullptr) return skip;

  Rng rng(c.options.seed, "deterministic");
  struct Call {
    BehaviorSample s;
    bool enter;
  };
  std::vector<Call> calls;
  for (const BehaviorSample& s : random_ticks(c.ref.workspace, rng, 512, 0, true))
    calls.push_back({s, calls.empty()});
  double t0 = 0.513;
  const std::vector<Trajectory> trs = smooth_trajectories(c.ref.workspace, rng, 1, 500);
  for (const Trajectory* tr : {&trs.front(), &trs.back()}) {
    for (std::size_t i = 0; i < tr->ticks.size(); ++i) {
      Call k{tr->ticks[i], i == 0};
      k.s.t += t0;
      calls.push_back(k);
    }
    t0 += static_cast<double>(tr->ticks.size() + 1) * kTickSeconds;
  }

  const vfix_behavior_info info = a->behavior_info();
  std::vector<std::string> seen;
  seen.reserve(calls.size());
  {
    BehaviorRig rig(info, c.ref.workspace.origin_probe);
    for (const Call& k : calls) {
      rig.tick(*a, k.s, k.enter);
      seen.push_back(rig.bytes());
    }
  }
  BehaviorRig rig(b->behavior_info(), c.ref.workspace.origin_probe);
  for (std::size_t i = 0; i < calls.size(); ++i) {
    rig.tick(*b, calls[i].s, calls[i].enter);
    if (rig.bytes() != seen[i])
      return CheckResult::fail("tick #" + std::to_string(i + 1) + " (" + describe_tick(calls[i].s) +
                               "): the two instances' outputs differ");
  }
  return CheckResult::pass(std::to_string(calls.size()) + " ticks bitwise equal on two instances")
      .metric("ticks", static_cast<double>(calls.size()));
}

}  // namespace vfix::conform
