// The devices of a run session: created from the spec's DeviceSpecs,
// configured and activated once, and kept for every generation of the scene
// that a reload (`vfix run --watch`) swaps in.
//
// A device binds its MODEL parameters (sim_slave.environment) when it is
// created, against the first generation's models: it keeps that
// SceneModels alive, and reads those models until the session ends. So a
// change of a device (its plugin or a parameter), of a model a device binds,
// or of the loop's rate needs a restart; restart_reason() says which.
//
// Threads: [main] for everything but master()/slave(), whose read/write the
// scene calls on the haptic thread.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "plugin/device_instance.hpp"
#include "plugin/registry.hpp"
#include "scene/build_common.hpp"
#include "scene/scene_models.hpp"
#include "scene/scene_spec.hpp"

namespace vfix {

class SceneDevices {
 public:
  // [main] Creates spec.master (required) and spec.slave (optional) with
  // `models`' host, unconfigured: the plugins have checked their
  // parameters (and bound their models) but opened nothing, no socket, no
  // link, no guardian slot. What `vfix check` builds. Errors name the
  // origin, the role and the plugin; a refused parameter is kInvalid.
  static std::unique_ptr<SceneDevices> create(const SceneSpec& spec,
                                              const plugin::Registry& registry,
                                              std::shared_ptr<SceneModels> models,
                                              BuildError* error);
  // [main] Configures the devices create() left unconfigured: their links
  // open and their peers answer. Not active yet (activate() just before the
  // loop starts, so that a scene that fails to build never switches a
  // device on). A failed configure is kResource.
  bool configure(BuildError* error);
  // [main] create() and configure().
  static std::unique_ptr<SceneDevices> open(const SceneSpec& spec,
                                            const plugin::Registry& registry,
                                            std::shared_ptr<SceneModels> models,
                                            BuildError* error);
  SceneDevices(const SceneDevices&) = delete;
  SceneDevices& operator=(const SceneDevices&) = delete;
  ~SceneDevices();  // deactivates (zero force) before the instances go

  // [main] Both devices on (commands follow) / off (zero force). deactivate()
  // tries both and returns the first failure's message, if any.
  bool activate(BuildError* error);
  std::optional<std::string> deactivate();

  plugin::DeviceInstance& master() noexcept { return *master_; }
  plugin::DeviceInstance* slave() noexcept { return slave_ ? &*slave_ : nullptr; }

  // [main] The specs they were opened from, for restart_reason().
  const std::optional<DeviceSpec>& master_spec() const noexcept { return master_spec_; }
  const std::optional<DeviceSpec>& slave_spec() const noexcept { return slave_spec_; }
  const std::vector<BuiltPlugin>& plugins() const noexcept { return plugins_; }

  // [main] The host the devices were created with (drain its log) and the
  // models they bind.
  plugin::Host& host() noexcept { return models_->host; }
  const std::shared_ptr<SceneModels>& models() const noexcept { return models_; }

 private:
  SceneDevices() = default;

  std::shared_ptr<SceneModels> models_;  // declared first: outlives the devices
  std::optional<plugin::DeviceInstance> master_, slave_;
  std::optional<DeviceSpec> master_spec_, slave_spec_;
  std::vector<BuiltPlugin> plugins_;
};

// [main] Why `next` cannot be swapped in while a session opened from
// `running` runs ("the master device changed", "the rate changed from 1000
// to 500 Hz", "model 'tissue', which the slave binds, changed"), or nullopt
// when a new generation can take over.
std::optional<std::string> restart_reason(const SceneSpec& running, const SceneSpec& next);

}  // namespace vfix
