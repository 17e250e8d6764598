// deterministic: the same hand motion must feel the same every time, and a
// recorded session must replay exactly (the recorder and the conformance
// seed both rely on it). Two fresh instances with the defaults, created
// together, each fed the same sequence in turn (the workspace samples with
// random velocities, then two closed paths tick by tick, the time advancing
// 1 ms a call): every call's elements must be bitwise equal. Output that
// depends on the wall clock, on a random source or on another instance
// fails here.
#include <cstring>

#include "conform/check.hpp"
#include "conform/probe.hpp"
#include "conform/rng.hpp"

namespace vfix::conform {

CheckResult check_deterministic(const Context& c) {
  CheckResult skip;
  std::unique_ptr<Instance> a = default_instance(c, &skip);
  if (a == nullptr) return skip;
  std::unique_ptr<Instance> b = default_instance(c, &skip);
  if (b == nullptr) return skip;

  Rng rng(c.options.seed, "deterministic");
  std::vector<vfix_fixture_input> inputs;
  double t = 0;
  for (const Vec3& p : c.ref.workspace.all()) {
    inputs.push_back(make_input(t, p, Vec3(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05),
                                           rng.uniform(-0.05, 0.05))));
    t += kTickSeconds;
  }
  const auto& loops = c.ref.workspace.loops;
  for (std::size_t k : {std::size_t{0}, loops.size() - 1}) {
    if (k >= loops.size()) continue;
    const auto& pts = loops[k].points;
    for (std::size_t i = 1; i < pts.size(); i += 2) {
      inputs.push_back(make_input(t, pts[i], (pts[i] - pts[i - 1]) / kTickSeconds));
      t += kTickSeconds;
    }
  }

  Elements out(element_capacity(a->info()));
  std::vector<uint32_t> counts;
  std::vector<vfix_vf_element> seen;
  for (const vfix_fixture_input& in : inputs) {
    out.evaluate(*a, in);
    counts.push_back(out.n);
    seen.insert(seen.end(), out.data.begin(), out.data.begin() + out.n);
  }
  std::size_t offset = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    out.evaluate(*b, inputs[i]);
    const Vec3 p(inputs[i].p_WT[0], inputs[i].p_WT[1], inputs[i].p_WT[2]);
    if (out.n != counts[i])
      return CheckResult::fail("call #" + std::to_string(i + 1) + " at " + mm(p) + ": " +
                               std::to_string(counts[i]) + " elements from the first instance, " +
                               std::to_string(out.n) + " from the second");
    if (out.n > 0 && std::memcmp(out.data.data(), &seen[offset], sizeof(vfix_vf_element) * out.n) != 0)
      return CheckResult::fail("call #" + std::to_string(i + 1) + " at " + mm(p) +
                               ": the two instances' elements differ");
    offset += out.n;
  }
  return CheckResult::pass(std::to_string(inputs.size()) + " calls bitwise equal on two instances")
      .metric("calls", static_cast<double>(inputs.size()));
}

}  // namespace vfix::conform
