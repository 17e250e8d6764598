// A SceneSpec built into a running scene: the one construction path of
// `vfix run`, for a script and for the command line's flags alike.
//
// A session opens its devices once (scene_devices.hpp); a *generation* is
// everything else: the models, the fixture and behaviour instances, the
// composition of the fixtures, the modes and the TeleopScene. A reload
// (`vfix run --watch`) builds a new generation off the haptic thread and
// swaps it in between two ticks (scene_switch.hpp); the old one is destroyed
// once the haptic thread has left it.
//
// Threads: build() and the destructor are [main] (they allocate, load files
// and create plugin instances); scene() is what the haptic thread ticks.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "plugin/behavior_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/registry.hpp"
#include "render/composition.hpp"
#include "scene/build_common.hpp"
#include "scene/mode_set.hpp"
#include "scene/scene_devices.hpp"
#include "scene/scene_models.hpp"
#include "scene/scene_spec.hpp"
#include "scene/teleop_scene.hpp"

namespace vfix::guard {
class GuardClient;
}

namespace vfix {

class Telemetry;

class SceneGeneration {
 public:
  // [main] Builds every part of `spec` but its devices, which `devices`
  // holds (opened from an equal device spec; see restart_reason). `models`:
  // this generation's, loaded from `spec` (load_models). `telemetry`, if
  // given, receives the scene's ticks and must outlive the generation.
  // Fixtures and modes are checked here as well as by the compiler: a
  // fixture index out of range, a child after its parent, a mode that needs
  // a slave the scene lacks, an unknown start mode are kInvalid errors, each
  // naming the element's origin and plugin; so is a plugin that refuses its
  // parameters. Null on error.
  static std::unique_ptr<SceneGeneration> build(const SceneSpec& spec,
                                                const plugin::Registry& registry,
                                                SceneDevices& devices,
                                                std::shared_ptr<SceneModels> models,
                                                Telemetry* telemetry, BuildError* error);
  SceneGeneration(const SceneGeneration&) = delete;
  SceneGeneration& operator=(const SceneGeneration&) = delete;
  ~SceneGeneration();

  // What the haptic thread ticks (through a SceneSwitch).
  TeleopScene& scene() noexcept { return *scene_; }
  const TeleopScene& scene() const noexcept { return *scene_; }
  // Null for a scene without modes (the fixed behaviour: the master feels
  // the fixtures' root, the slave follows the master).
  ModeSet* modes() noexcept { return modes_.get(); }
  const ModeSet* modes() const noexcept { return modes_.get(); }

  // [main] For rules, reports and tests.
  const model::ModelLibrary& models() const noexcept { return models_->library; }
  // [main] For reclaim(): the models themselves are shared with the haptic thread.
  model::ModelLibrary& models() noexcept { return models_->library; }
  plugin::Host& host() noexcept { return models_->host; }
  const std::vector<BuiltPlugin>& plugins() const noexcept { return plugins_; }
  const render::Composition& composition() const noexcept { return composition_; }
  // [main] Before the generation's loop runs (vfix check's priority probe
  // evaluates it); never while a haptic thread ticks it.
  render::Composition& composition() noexcept { return composition_; }
  // The composition node built for spec node `i`.
  render::Composition::NodeId node(uint32_t i) const { return node_ids_.at(i); }
  const std::deque<plugin::FixtureInstance>& fixtures() const noexcept { return fixtures_; }
  const std::deque<plugin::BehaviorInstance>& behaviors() const noexcept { return behaviors_; }
  // The element room the scene was sized with (SceneOptions::max_elements).
  uint32_t max_elements() const noexcept { return max_elements_; }

  // [main, once the haptic thread has left this generation] What each
  // fixture and behaviour instance's calls made the rt guard count
  // (plugin/rt_tally.hpp), with its entry of plugins(), in that order. The
  // devices are the session's (SceneDevices), not listed here.
  struct InstanceRt {
    const BuiltPlugin* plugin;
    rt::Counts counts;
  };
  std::vector<InstanceRt> rt_counts() const;
  // [main, while the loop runs] The same so far (the live view's warnings).
  std::vector<InstanceRt> rt_counts_now() const;

 private:
  SceneGeneration() = default;
  std::vector<InstanceRt> instance_rt(bool now) const;
  bool build_fixtures(const SceneSpec& spec, const plugin::Registry& registry, BuildError* error);
  bool build_composition(const SceneSpec& spec, BuildError* error);
  bool build_modes(const SceneSpec& spec, const plugin::Registry& registry, bool has_slave,
                   BuildError* error);

  // Declared in the order they depend on each other: destroyed in reverse,
  // the scene first, the models and their host last.
  std::shared_ptr<SceneModels> models_;
  std::deque<plugin::FixtureInstance> fixtures_;    // stable addresses: leaves point at them
  std::deque<plugin::BehaviorInstance> behaviors_;  // stable addresses: modes point at them
  render::Composition composition_;
  std::vector<render::Composition::NodeId> node_ids_;
  std::unique_ptr<ModeSet> modes_;
  std::unique_ptr<TeleopScene> scene_;
  std::vector<BuiltPlugin> plugins_;
  uint32_t max_elements_ = 0;
};

// A whole scene from `spec`: its models, its devices created on them, and
// its first generation on the same models. Built in two steps, so that
// `vfix check` and `vfix run` refuse a script by the same code:
// - prepare_scene: everything short of opening a device. The models loaded
//   (meshes read and repaired, curves fitted, scan plans planned), every
//   device instance created unconfigured (its parameters checked, the
//   models it binds found), every fixture and behaviour instance created,
//   the composition, the modes and the rules resolved on them. No socket,
//   link or guardian slot is opened, nothing is switched on. `vfix check`
//   stops here and destroys it.
// - open_scene: the devices configured (their links open, their peers
//   answer), not active yet: SceneDevices::activate just before the loop.
struct BuiltScene {
  std::unique_ptr<SceneDevices> devices;
  std::unique_ptr<SceneGeneration> generation;  // destroyed before the devices
};
using PreparedScene = BuiltScene;  // a BuiltScene whose devices are not configured yet

// [main] nullopt on error; the error names the spec element's origin
// (BuildError::origin) when it has one. `telemetry` (may be null) as for
// SceneGeneration::build. `guard` (may be null): the guardian the devices'
// host offers them (plugin::Host::set_guard), taken when they configure;
// it must outlive the devices.
std::optional<PreparedScene> prepare_scene(const SceneSpec& spec, const plugin::Registry& registry,
                                           Telemetry* telemetry, BuildError* error,
                                           guard::GuardClient* guard = nullptr);
// [main] Configures a prepared scene's devices; false (kResource) when one
// cannot open its link or its peer does not answer.
bool open_scene(PreparedScene& scene, BuildError* error);
// [main] prepare_scene, then open_scene.
std::optional<BuiltScene> build_scene(const SceneSpec& spec, const plugin::Registry& registry,
                                      Telemetry* telemetry, BuildError* error,
                                      guard::GuardClient* guard = nullptr);

}  // namespace vfix
