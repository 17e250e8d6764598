// The script's rules at run time: `on <trigger> [in <modes>] -> <actions>`,
// evaluated by the behaviour-selection thread (the paper's Behavior
// Selection process, ~100 Hz), never by the haptic thread. A rule reads the
// scene's telemetry, the modes' done flags and the models (closest-point
// queries from this thread), and acts by requesting a mode switch, a stop or
// a model update; the haptic thread performs a switch between two ticks.
//
// Semantics (docs/dsl.md): events fire once per occurrence (a press, a mode
// becoming done, a timer passing); conditions fire when they become true,
// not while they stay true. A rule with `in` modes is armed only while one of
// them is active; its condition's edge is tracked only while armed, so a
// condition already true when the mode is entered fires on entering. Rules
// are evaluated in script order; a stop ends the evaluation of that period.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vfix/abi.h>

#include "scene/scene_spec.hpp"
#include "scene/telemetry.hpp"

namespace vfix {

class ModeSet;
namespace model {
class ModelLibrary;
}

// What a rule did, for the run's report and log.
struct RuleFiring {
  uint32_t rule = 0;  // index into the spec's rules
  double t = 0;       // s, telemetry time when it fired
};

class RuleRunner {
 public:
  struct Actions {
    std::function<void()> stop;                        // end the run
    std::function<bool(const UpdateAction&, std::string* error)> update;  // may be empty
  };

  // [main] Resolves names once: modes against `modes`, models against
  // `models`, devices against what the telemetry carries. Throws
  // std::invalid_argument naming the rule's origin for a name that does not
  // resolve (the compiler has checked them: this is an invariant).
  RuleRunner(std::vector<RuleSpec> rules, ModeSet& modes, const model::ModelLibrary& models,
             Actions actions);
  ~RuleRunner();
  RuleRunner(const RuleRunner&) = delete;
  RuleRunner& operator=(const RuleRunner&) = delete;

  // [behaviour-selection thread] One evaluation period: reads `telemetry`
  // (this runner is its only reader), evaluates every rule, acts. Returns
  // the rules that fired this period.
  const std::vector<RuleFiring>& step(Telemetry& telemetry);

  // [after the thread has stopped] Firings of each rule, in spec order.
  const std::vector<uint64_t>& fire_counts() const noexcept { return counts_; }
  const std::vector<RuleSpec>& rules() const noexcept { return rules_; }
  // Why actions failed (an update refused, or no update handler), in order.
  const std::vector<std::string>& errors() const noexcept { return errors_; }

 private:
  struct Rule;  // a spec with its names resolved and its edge state
  bool armed(const Rule& r) const noexcept;
  bool triggered(Rule& r, bool armed, uint32_t master_presses, uint32_t slave_presses);
  double measure(Rule& r) const noexcept;
  void act(uint32_t index, bool* stopped);

  std::vector<RuleSpec> rules_;
  std::vector<Rule> resolved_;
  ModeSet& modes_;
  Actions actions_;
  std::vector<uint64_t> counts_;
  std::vector<RuleFiring> fired_;
  std::vector<std::string> errors_;
  TelemetrySample sample_;
};

// The behaviour-selection thread: runs `runner.step()` every `period_s` until
// stopped. [main] start/stop; the runner must outlive it.
class BehaviorSelection {
 public:
  BehaviorSelection(RuleRunner& runner, Telemetry& telemetry, double period_s = 0.01);
  ~BehaviorSelection();  // stops and joins
  BehaviorSelection(const BehaviorSelection&) = delete;
  BehaviorSelection& operator=(const BehaviorSelection&) = delete;
  void start();  // [main] idempotent
  void stop();   // [main] joins; idempotent
  uint64_t periods() const noexcept;  // [any] evaluation periods run
  // [main, while stopped] Called on the selection thread after a period in
  // which rules fired, with those firings (the live view's events).
  void set_on_fired(std::function<void(const std::vector<RuleFiring>&)> on_fired);
 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfix
