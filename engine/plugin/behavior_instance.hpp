// A running behaviour (the paper's TeleOp modes): RAII over one behaviour
// plugin instance.
#pragma once

#include "plugin/instance.hpp"
#include "plugin/rt_tally.hpp"

#include <vfix/abi.h>

namespace vfix::plugin {

class BehaviorInstance {
 public:
  // [main-thread] nullopt and a reason when the entry is not a behaviour or
  // the plugin refuses its parameters. `host` must outlive the instance.
  static std::optional<BehaviorInstance> create(const PluginEntry& entry, const ParamSet& params,
                                                const Host& host, std::string* error);

  // [haptic-thread] The behaviour becomes the active one at this tick.
  void enter(const vfix_behavior_input& in) noexcept {
    const rt::Counts before = RtTally::before();
    api_->enter(base_.get(), &in);
    rt_.after(before);
  }

  // [haptic-thread] One tick. `out` arrives preset (fixture elements
  // preloaded, slave command NONE); a plugin that reports more elements than
  // the buffer holds is clamped.
  void evaluate(const vfix_behavior_input& in, vfix_behavior_output& out) noexcept {
    const rt::Counts before = RtTally::before();
    api_->evaluate(base_.get(), &in, &out);
    rt_.after(before);
    if (out.master_count > out.master_capacity) out.master_count = out.master_capacity;
  }
  // [main-thread, after the loop] What enter's and evaluate's calls made the
  // rt guard count on an armed thread (plugin/rt_tally.hpp).
  const rt::Counts& rt_counts() const noexcept { return rt_.counts(); }
  // [any thread, while the loop runs] The same so far (RtTally::counts_now).
  rt::Counts rt_counts_now() const noexcept { return rt_.counts_now(); }

  // [main-thread] A runtime parameter, safe while evaluate runs.
  bool set_param(std::string_view assignment, std::string* error) {
    return base_.set_param(api_->set_param, assignment, error);
  }
  bool set_param(std::string_view name, double value, std::string* error) {
    return base_.set_param(api_->set_param, name, value, error);
  }

  // [thread-safe]
  vfix_behavior_info info() const;

  std::string_view name() const { return base_.name(); }
  const ParamSet& params() const { return base_.params(); }

 private:
  BehaviorInstance(Instance base, const vfix_behavior_api* api)
      : base_(std::move(base)), api_(api) {}
  Instance base_;
  const vfix_behavior_api* api_;
  RtTally rt_;
};

}  // namespace vfix::plugin
