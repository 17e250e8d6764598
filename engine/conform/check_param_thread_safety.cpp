// param-thread-safety: the surgeon (or a behaviour rule) turns a knob while
// the haptic thread evaluates; a half-applied value (a vector with one new
// component, a gain paired with the wrong frame) is a force nobody set.
// For each runtime parameter, two in-range values A and B (a quarter and
// three quarters of the range; 0 and 1 for a bool), and a fixed input where
// the outputs under A and under B differ (searched among the workspace
// samples). Sequentially: A's and B's outputs at that input. Then one
// thread evaluates the input in a loop while this one alternates A and B
// (sleeping 20 us between updates, a busy main thread's pace) for kSeconds: every
// output must be bitwise A's or B's, and the instance must still give A's
// after a last set to A. A fixture whose output at a fixed input is not
// repeatable SKIPs (deterministic reports it).
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "conform/check.hpp"
#include "conform/fixed_probe.hpp"
#include "conform/probe.hpp"

namespace vfix::conform {
namespace {

constexpr double kSeconds = 0.04;
constexpr auto kPace = std::chrono::microseconds(20);
constexpr int kSearch = 96;

bool two_values(const vfix_param_desc& q, vfix_param_value& a, vfix_param_value& b) {
  a = vfix_param_value{};
  b = vfix_param_value{};
  const double lo = q.min, span = q.max - q.min;
  switch (q.type) {
    case VFIX_PARAM_BOOL: a.number = 0; b.number = 1; return true;
    case VFIX_PARAM_INT:
      a.number = std::round(lo + 0.25 * span);
      b.number = std::round(lo + 0.75 * span);
      if (a.number == b.number) {
        a.number = q.min;
        b.number = q.max;
      }
      return a.number != b.number;
    case VFIX_PARAM_REAL:
      a.number = lo + 0.25 * span;
      b.number = lo + 0.75 * span;
      return a.number != b.number;
    case VFIX_PARAM_VEC3:
      for (int k = 0; k < 3; ++k) {
        a.vec[k] = lo + 0.25 * span;
        b.vec[k] = lo + 0.75 * span;
      }
      return a.vec[0] != b.vec[0];
    default: return false;
  }
}

// The output at `p` once it has settled (two calls in a row agree), or
// false when it does not.
// Three equal probes in a row: an output that drifts by itself (a clock, a
// counter) can repeat twice by chance, and would then make every output
// under the alternating writes look torn.
bool settled(FixedProbe& probe, const Vec3& p, std::string& out) {
  std::string again;
  probe.at(p, out);
  int repeats = 0;
  for (int i = 0; i < 8; ++i) {
    probe.at(p, again);
    if (out == again) {
      if (++repeats == 2) return true;
    } else {
      repeats = 0;
      std::swap(out, again);
    }
  }
  return false;
}

}  // namespace

CheckResult check_param_thread_safety(const Context& c) {
  const vfix_plugin_descriptor& d = c.subject.desc();
  const std::vector<Vec3> samples = c.ref.workspace.all();
  int tested = 0;
  uint64_t total_calls = 0, total_updates = 0;
  std::string weak;
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const vfix_param_desc& q = d.params[i];
    vfix_param_value va, vb;
    if ((q.flags & VFIX_PARAM_FLAG_RUNTIME) == 0 || !two_values(q, va, vb)) continue;
    CheckResult skip;
    std::unique_ptr<Instance> f = default_instance(c, &skip);
    if (f == nullptr) return skip;
    FixedProbe probe(c, *f);
    std::string out_a, out_b;
    std::string error;
    auto set = [&](const vfix_param_value& v) { return f->set_param(i, v, &error) == 0; };

    Vec3 in = samples.front();
    bool differ = false;
    for (int s = 0; s < kSearch && s < static_cast<int>(samples.size()); ++s) {
      in = samples[static_cast<std::size_t>(s) * samples.size() / kSearch];
      if (!set(va))
        return CheckResult::fail(std::string("set_param refused the in-range value A for '") + q.name +
                                 "': " + error);
      if (!settled(probe, in, out_a))
        return CheckResult::skip(std::string("the output at a fixed input is not repeatable (see "
                                             "deterministic), so torn updates of '") + q.name +
                                 "' cannot be told apart");
      if (!set(vb))
        return CheckResult::fail(std::string("set_param refused the in-range value B for '") + q.name +
                                 "': " + error);
      if (!settled(probe, in, out_b))
        return CheckResult::skip("the output at a fixed input is not repeatable (see deterministic)");
      if (out_a != out_b) {
        differ = true;
        break;
      }
    }
    if (!differ) weak += std::string(weak.empty() ? "" : ", ") + q.name;

    std::atomic<bool> stop{false};
    std::atomic<uint64_t> calls{0}, torn{0};
    std::thread evaluator([&] {
      FixedProbe mine(c, *f);
      std::string now;
      while (!stop.load(std::memory_order_acquire)) {
        mine.at(in, now);
        calls.fetch_add(1, std::memory_order_relaxed);
        if (now != out_a && now != out_b) torn.fetch_add(1, std::memory_order_relaxed);
      }
    });
    uint64_t updates = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(kSeconds);
    bool refused = false;
    while (std::chrono::steady_clock::now() < end) {
      refused = refused || !set(updates % 2 == 0 ? va : vb);
      ++updates;
      std::this_thread::sleep_for(kPace);
    }
    stop.store(true, std::memory_order_release);
    evaluator.join();
    total_calls += calls.load();
    total_updates += updates;
    if (refused)
      return CheckResult::fail(std::string("set_param refused an in-range value of '") + q.name +
                               "' while evaluating: " + error);
    if (torn.load() > 0)
      return CheckResult::fail(std::to_string(torn.load()) + " of " + std::to_string(calls.load()) +
                               " outputs while '" + q.name + "' alternated between two values were "
                               "neither value's output (torn state) at " + mm(in));
    std::string last;
    if (!set(va) || !settled(probe, in, last) || last != out_a)
      return CheckResult::fail(std::string("after the concurrent updates, '") + q.name +
                               "' set to A no longer gives A's output");
    ++tested;
  }
  if (tested == 0) return CheckResult::pass("no runtime parameters to update");
  return CheckResult::pass(std::to_string(tested) + " runtime parameters, " +
                           std::to_string(total_updates) + " updates during " +
                           std::to_string(total_calls) + " concurrent calls, no torn output" +
                           (weak.empty() ? "" : "; no sample told the values of " + weak + " apart"))
      .metric("updates", static_cast<double>(total_updates))
      .metric("calls", static_cast<double>(total_calls));
}

}  // namespace vfix::conform
