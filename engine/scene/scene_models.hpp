// The models of one scene generation and the plugin host bound to them: what
// a spec's MODEL and CURVE parameters resolve against. Loaded surfaces
// first, then the curves (a curve may lie on a surface).
//
// Shared ownership on purpose: every instance created with `host` must die
// before it, and the session's devices, created once with the first
// generation's host, outlive that generation (scene_devices.hpp).
//
// [main] Loading reads files and allocates; the library's find() and the
// host's log are [thread-safe] once loading is over.
#pragma once

#include <memory>
#include <string>

#include "model/model_library.hpp"
#include "plugin/host.hpp"
#include "scene/build_common.hpp"
#include "scene/scene_spec.hpp"

namespace vfix {

struct SceneModels {
  SceneModels() { host.set_models(&library); }
  SceneModels(const SceneModels&) = delete;
  SceneModels& operator=(const SceneModels&) = delete;

  model::ModelLibrary library;  // declared first: outlives the host's users
  plugin::Host host;
};

// [main] The spec's surfaces and curves, each error naming its origin and
// file; null on the first failure.
std::shared_ptr<SceneModels> load_models(const SceneSpec& spec, BuildError* error);

}  // namespace vfix
