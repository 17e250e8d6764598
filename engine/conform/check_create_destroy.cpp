// create-destroy: create() must accept every parameter set the schema
// allows, since the host checks values against it and nothing else. The
// sets: the defaults (twice), every value at its minimum, every value at
// its maximum, and kRandomSets drawn from the seed. A fixture evaluates a
// few workspace samples before it is destroyed, a behaviour enters and
// evaluates a few ticks (under ASan a leak or a use-after-free shows here;
// a behaviour without a slave is no-slave's business).
#include "conform/behavior_samples.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {
namespace {

constexpr int kRandomSets = 16;
constexpr std::size_t kSmokeSamples = 8;

}  // namespace

CheckResult check_create_destroy(const Context& c) {
  const Subject& s = c.subject;
  Rng rng(c.options.seed, "create-destroy");
  struct Case {
    std::string name;
    plugin::ParamSet params;
    bool random;
  };
  std::vector<Case> cases;
  cases.push_back({"the defaults", s.defaults(), false});
  cases.push_back({"the defaults (again)", s.defaults(), false});
  cases.push_back({"every value at its minimum", s.extreme_params(true), false});
  cases.push_back({"every value at its maximum", s.extreme_params(false), false});
  for (int i = 0; i < kRandomSets; ++i)
    cases.push_back({"random set #" + std::to_string(i + 1), s.random_params(rng), true});

  const std::vector<Vec3> samples = c.ref.workspace.all();
  for (const Case& k : cases) {
    std::string error;
    std::unique_ptr<Instance> f = Instance::create(s, k.params, &error);
    if (f == nullptr)
      return CheckResult::fail("refused " + k.name + " {" + Subject::describe(k.params) +
                               "}: " + error + (k.random ? replay(c) : ""));
    if (s.is_behavior()) {
      BehaviorRig rig(f->behavior_info(), c.ref.workspace.origin_probe);
      Rng ticks(c.options.seed, "create-destroy ticks");
      const std::vector<BehaviorSample> in =
          random_ticks(c.ref.workspace, ticks, kSmokeSamples, 0, false);
      for (std::size_t i = 0; i < in.size(); ++i) rig.tick(*f, in[i], i == 0);
    }
    if (s.is_fixture()) {
      Elements out(element_capacity(f->info()));
      for (std::size_t i = 0; i < kSmokeSamples && i < samples.size(); ++i)
        out.evaluate(*f, make_input(0.001 * static_cast<double>(i),
                                    samples[i * samples.size() / kSmokeSamples], Vec3::Zero()));
    }
  }
  return CheckResult::pass(std::to_string(cases.size()) + " parameter sets created and destroyed")
      .metric("sets", static_cast<double>(cases.size()));
}

}  // namespace vfix::conform
