// A running fixture: RAII over one fixture plugin instance.
#pragma once

#include "plugin/instance.hpp"
#include "plugin/rt_tally.hpp"

#include <vfix/abi.h>

namespace vfix::plugin {

class FixtureInstance {
 public:
  // [main-thread] nullopt and a reason when the entry is not a fixture or
  // the plugin refuses its parameters. `host` must outlive the instance.
  static std::optional<FixtureInstance> create(const PluginEntry& entry, const ParamSet& params,
                                               const Host& host, std::string* error);

  // [haptic-thread] At most `capacity` elements into `out`; how many.
  // Nothing here allocates, locks or throws; a plugin claiming more than
  // `capacity` is clamped.
  uint32_t evaluate(const vfix_fixture_input& in, vfix_vf_element* out,
                    uint32_t capacity) noexcept {
    const rt::Counts before = RtTally::before();
    const uint32_t n = api_->evaluate(base_.get(), &in, out, capacity);
    rt_.after(before);
    return n < capacity ? n : capacity;
  }
  // [main-thread, after the loop] What evaluate's calls made the rt guard
  // count on an armed thread (plugin/rt_tally.hpp).
  const rt::Counts& rt_counts() const noexcept { return rt_.counts(); }
  // [any thread, while the loop runs] The same so far (RtTally::counts_now).
  rt::Counts rt_counts_now() const noexcept { return rt_.counts_now(); }

  // [main-thread] A runtime parameter, safe while evaluate runs:
  // "stiffness=0.8 N/mm", or a value in the schema's unit.
  bool set_param(std::string_view assignment, std::string* error) {
    return base_.set_param(api_->set_param, assignment, error);
  }
  bool set_param(std::string_view name, double value, std::string* error) {
    return base_.set_param(api_->set_param, name, value, error);
  }

  // [thread-safe]
  vfix_fixture_info info() const;

  std::string_view name() const { return base_.name(); }
  const ParamSet& params() const { return base_.params(); }

 private:
  FixtureInstance(Instance base, const vfix_fixture_api* api) : base_(std::move(base)), api_(api) {}
  Instance base_;
  const vfix_fixture_api* api_;
  RtTally rt_;
};

}  // namespace vfix::plugin
