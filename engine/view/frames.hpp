// The live view's messages (docs/view.md): JSON text for hello, scene,
// frame and event, and the binary mesh message. Built off the haptic
// thread (they allocate): frames on the decimator thread, scenes on the
// main thread.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "scene/spec_params.hpp"
#include <nlohmann/json_fwd.hpp>

#include "scene/telemetry.hpp"

namespace vfix {
class SceneGeneration;
struct SceneSpec;
namespace model {
class Model;
class ModelLibrary;
}
}

namespace vfix::view {
class MeshDecimator;
}

namespace vfix::view {

struct HelloInfo {
  std::string source = "live";  // or "replay"
  bool read_only = true;
  double rate_hz = 1000;         // the haptic loop's
  std::string script;
};

// The names a frame is encoded with, taken from the scene.
struct SceneNames {
  std::vector<std::string> fixtures;  // the fixture index of element_leaf
  std::vector<std::string> modes;     // by mode index
};

// A scan plan of the scene (a `curve NAME = scan_plan(...)` model,
// explore/scan_plan.hpp) and the modes whose behaviour follows it (a mode
// whose plugin's curve parameter names it: autonomous_scan's `pattern`).
struct ScanPlanRef {
  std::string curve;               // the curve model's name
  std::vector<std::string> modes;  // by name, script order
};

// [main] The scan plans of `spec`, in script order. The scene message's
// `scan_plan` is the first that a mode follows, else the first
// (shown_scan_plan's index; -1: none).
std::vector<ScanPlanRef> scan_plans_of(const SceneSpec& spec);
int shown_scan_plan(const std::vector<ScanPlanRef>& plans);

// What the decimator gathered over the ticks a frame covers.
struct FrameStats {
  double f_max = 0, f_min = 0;  // N, |master force|
  uint64_t samples = 0;         // distinct ticks seen
  // m, at the frame's tick: the master tool's signed distance to the
  // surface and its distance to the path (the frame's "distance"); NaN:
  // not known (sent as null).
  double surface = std::numeric_limits<double>::quiet_NaN();
  double path = std::numeric_limits<double>::quiet_NaN();
  // The scan's progress while a mode that follows the shown scan plan is
  // active (the frame's "scan"; NaN: none): the slave probe's closest
  // point on the plan (its arc length s, m, and segment), from the
  // slave's position at the frame's tick. The plan's points have z = 0
  // (the force control finds the height), so that point is the one
  // closest in x and y.
  double scan_s = std::numeric_limits<double>::quiet_NaN();
  double scan_length = 0;  // m, the plan's
  uint32_t scan_segment = 0;
};

std::string encode_hello(const HelloInfo& hello);

// [main] The scene message for `g` and one binary mesh message per surface
// model (in `meshes`); `generation` numbers the scene (the page redraws on a
// new one). A mesh above the decimator's budget (kMaxDisplayTriangles) is
// sent decimated (display_mesh.hpp) when `decimator` has made it, else it
// is queued there and the model goes "pending" without a binary message
// (`*pending` set): encode the scene again, with the same generation, once
// the decimator's ready_count() moved. Null `decimator`: decimated here, at
// once (tests; it takes seconds for millions of triangles).
// `instances`, if given, become the message's "instances" (each plugin
// instance with its parameters' values, units and ranges); a fixture's or
// behaviour's number, vector, flag or string is "editable" when
// `changes_allowed` (--view-allow-changes).
// `plans`: the scene's scan plans (scan_plans_of its spec; null: none
// known): their models are marked "scan_plan": true and the shown one is
// the message's "scan_plan".
std::string encode_scene(const SceneGeneration& g, uint64_t generation,
                         std::vector<std::string>* meshes, SceneNames* names,
                         MeshDecimator* decimator = nullptr, bool* pending = nullptr,
                         const std::vector<InstanceParams>* instances = nullptr,
                         bool changes_allowed = false,
                         const std::vector<ScanPlanRef>* plans = nullptr);

// A fixture of a scene message that is not a live scene's (a replay's:
// the bag's fixture labels, with the script's plugin where it is known).
struct SceneFixture {
  std::string name;
  std::string plugin;  // empty: not known
};

// [main] A scene message from models alone (`vfix view BAG`): the models of
// `library` (null: none) and their binary meshes as encode_scene sends
// them (decimated as there), the fixtures and modes as given; the scan
// plans as encode_scene's.
std::string encode_models_scene(const model::ModelLibrary* library, uint64_t generation,
                                const std::vector<SceneFixture>& fixtures,
                                const std::vector<std::string>& modes, bool has_slave,
                                std::vector<std::string>* meshes,
                                MeshDecimator* decimator = nullptr, bool* pending = nullptr,
                                const std::vector<ScanPlanRef>* plans = nullptr);

// The binary mesh message: "VFXM", u32 id, u32 generation, u32 V, u32 T,
// V*3 float32 (m), T*3 uint32, little-endian.
std::string encode_mesh(uint32_t id, uint32_t generation, const float* xyz, uint32_t vertices,
                        const uint32_t* indices, uint32_t triangles);

// A frame without its "dropped" field (the server adds each client's). The
// per-fixture force is the sample's when the scene attributed it
// (fixture_count > 0), else computed here from the fixture's elements at
// the master's pose (unsaturated).
std::string encode_frame(const TelemetrySample& s, const FrameStats& stats,
                         const SceneNames& names);

// [the caller's thread, with its own `cache`] The scan's progress: the
// slave's closest point on `plan` into stats' scan_*; false (stats
// untouched) when the query fails.
bool scan_progress(const model::Model& plan, const Vec3& slave_p_W, vfix_query_cache* cache,
                   FrameStats* stats);
// A frame's "scan" field from stats' scan_* (none when scan_s is NaN).
void put_scan(nlohmann::json& frame, const FrameStats& stats);

std::string encode_event(double t, const std::string& kind, const std::string& text);

}  // namespace vfix::view
