// The plugin under test, as a check (in its child process) sees it: loaded
// on its own, with a host whose models are the reference ones, and
// instances driven through the C ABI only (nothing of the engine's
// wrappers stands between the suite and the plugin).
#pragma once

#include <vfix/abi.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "conform/reference.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"

namespace vfix::conform {

class Rng;

class Subject {
 public:
  // [main-thread] Loads `file` with the loader's checks; the subject is
  // its registered plugin `which` (in the factory's order). Null and the
  // loader's reason when refused.
  static std::unique_ptr<Subject> load(const std::filesystem::path& file, const Reference& ref,
                                       std::string* error, uint32_t which = 0);
  // How many plugins of the library were registered.
  uint32_t plugin_count() const { return count_; }
  // What the loader refused of the library's other plugins ("" when none).
  const std::string& refused() const { return refused_; }
  Subject(const Subject&) = delete;
  Subject& operator=(const Subject&) = delete;

  const plugin::PluginEntry& entry() const { return *entry_; }
  const vfix_plugin_descriptor& desc() const { return *entry_->desc; }
  bool is_fixture() const { return entry_->kind == VFIX_KIND_FIXTURE; }
  bool is_behavior() const { return entry_->kind == VFIX_KIND_BEHAVIOR; }
  const plugin::Host& host() const { return host_; }
  const Reference& reference() const { return *ref_; }

  // The schema's defaults with every MODEL parameter naming the reference
  // surface and every CURVE parameter the reference curve.
  plugin::ParamSet defaults() const;
  // Defaults with every REAL, INT, BOOL and VEC3 value drawn uniformly in
  // its range (BOOL and INT: each allowed value).
  plugin::ParamSet random_params(Rng& rng) const;
  // Every ranged value at its minimum (low) or maximum (!low).
  plugin::ParamSet extreme_params(bool low) const;
  // "stiffness=812.5, point=(1, 2, 3)": what a set holds, for a message.
  static std::string describe(const plugin::ParamSet& p);

 private:
  Subject() = default;
  plugin::Registry registry_;
  const plugin::PluginEntry* entry_ = nullptr;
  uint32_t count_ = 0;
  std::string refused_;
  plugin::Host host_;
  const Reference* ref_ = nullptr;
};

// One plugin instance through the C ABI. [main-thread] except evaluate.
class Instance {
 public:
  // Null and the plugin's reason when create() refuses.
  static std::unique_ptr<Instance> create(const Subject& s, const plugin::ParamSet& params,
                                          std::string* error);
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  void* get() const noexcept { return instance_; }
  const vfix_fixture_api* fixture() const noexcept { return fixture_; }
  const vfix_device_api* device() const noexcept { return device_; }
  const vfix_behavior_api* behavior() const noexcept { return behavior_; }

  // Fixtures only. [haptic-thread]
  uint32_t evaluate(const vfix_fixture_input& in, vfix_vf_element* out, uint32_t capacity) const noexcept {
    return fixture_->evaluate(instance_, &in, out, capacity);
  }
  vfix_fixture_info info() const;
  // Behaviours only. [haptic-thread]
  void enter(const vfix_behavior_input& in) const noexcept { behavior_->enter(instance_, &in); }
  void evaluate(const vfix_behavior_input& in, vfix_behavior_output& out) const noexcept {
    behavior_->evaluate(instance_, &in, &out);
  }
  vfix_behavior_info behavior_info() const;
  // The plugin's own set_param (fixture, behaviour or device), no host check before
  // it: 0 when accepted; `error` gets what the plugin wrote.
  int32_t set_param(uint32_t index, const vfix_param_value& v, std::string* error) const;
  bool has_set_param() const noexcept;

 private:
  Instance() = default;
  const vfix_plugin_factory* factory_ = nullptr;
  uint32_t index_ = 0;
  void* instance_ = nullptr;
  const vfix_fixture_api* fixture_ = nullptr;
  const vfix_device_api* device_ = nullptr;
  const vfix_behavior_api* behavior_ = nullptr;
};

// A tool at rest-free pose: identity orientation, no spin.
vfix_fixture_input make_input(double t, const Vec3& p, const Vec3& v);

// Room for what a fixture may return, whatever it declares (at least 64).
uint32_t element_capacity(const vfix_fixture_info& info);

}  // namespace vfix::conform
