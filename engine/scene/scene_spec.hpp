// The plain description of a scene that the engine runs: what a DSL script
// compiles to (engine/dsl/) and what `vfix run`'s flags build. No syntax
// survives here: every value is typed and in SI, every reference is a name
// that the compiler has checked exists, every path is absolute (or as the
// user gave it on the command line). The engine builds and runs it
// (scene_build.hpp) and never sees a script.
//
// Main thread only: plain data, copied and compared freely.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "model/model_library.hpp"

namespace vfix {

// Where a spec element came from, for messages at run time ("demo.vfx:12:
// mode scan: the plugin refused: ..."). Empty file: the command line.
struct SpecOrigin {
  std::string file;
  uint32_t line = 0;
  uint32_t column = 0;
  // Characters of the span on its line (the name of a call, a value), for a
  // caret under it when a later step refuses it (0: not known).
  uint32_t length = 0;
  std::string text() const;  // "demo.vfx:12:3" or "" for the command line
  // Without it the defaulted == of the specs that carry an origin is
  // deleted (clang: -Wdefaulted-function-deleted).
  bool operator==(const SpecOrigin&) const = default;
};

// One parameter value, already checked against the plugin's schema by the
// compiler (type, range) and in the schema's SI unit.
struct ParamValue {
  std::string name;                  // the schema's parameter name
  uint32_t type = 0;                 // vfix_param_type
  double number = 0;                 // REAL (SI), INT, BOOL (0/1)
  std::array<double, 3> vec{};       // VEC3 (SI)
  std::string text;                  // STRING, or the model name of MODEL/CURVE
  SpecOrigin origin;
  bool operator==(const ParamValue&) const = default;
};

// A plugin instance: its registry name and the parameters the script set
// (the others keep the schema's defaults).
struct PluginSpec {
  std::string plugin;
  std::vector<ParamValue> params;
  SpecOrigin origin;
  bool operator==(const PluginSpec&) const = default;
};

struct DeviceSpec {
  std::string role;  // "master" or "slave"
  PluginSpec plugin;
  bool operator==(const DeviceSpec&) const = default;
};

struct SurfaceSpec {
  std::string name;
  model::SurfaceSource source;  // path absolute; units converted by the loader
  SpecOrigin origin;
};

// scan_plan(...): the curve's file holds a scan region (a start point, then
// via points) and the curve is the raster covering it (explore/scan_plan.hpp),
// planned when the scene's models are loaded (scene_models.cpp); the source's
// `fit` and `on_surface` are then not used.
struct ScanPlanSpec {
  double spacing = 0;     // m; > 0: plan a raster; 0: the file is the curve
  double direction = 0;   // rad about +z from +x: the lines' direction
  bool shortest = false;  // the direction of the shortest path instead (NLopt)
  bool operator==(const ScanPlanSpec&) const = default;
};

struct CurveSpec {
  std::string name;
  model::CurveSource source;  // on_surface names a SurfaceSpec
  ScanPlanSpec plan;
  SpecOrigin origin;
};

struct FixtureSpec {
  std::string name;  // the script's name for the instance
  PluginSpec plugin;
};

// A node of a fixture composition (render/composition.hpp): a tree whose
// leaves are fixture instances. Nodes refer to each other by index into
// SceneSpec::nodes; children come before their parents.
struct CompositionNode {
  enum class Op : uint8_t { kFixture, kSum, kGate, kPriority, kScale };
  Op op = Op::kFixture;
  uint32_t fixture = 0;            // kFixture: index into SceneSpec::fixtures
  std::vector<uint32_t> children;  // kSum, kPriority (>= 1), kGate, kScale (1)
  double distance_m = 0;           // kGate: engage within this distance
  double hysteresis_m = 0;         // kGate: released beyond distance + this
  double factor = 1;               // kScale
  // The script's name for a composite (`fixture guide = priority(...)`);
  // empty for a leaf (its fixture has the name) and for unnamed inner nodes.
  std::string name;
  SpecOrigin origin;
};

struct ModeSpec {
  std::string name;  // the script's name for the mode
  PluginSpec plugin; // a behaviour plugin
  // The fixtures the master renders in this mode (an index into nodes), or
  // none: the behaviour gets no fixture elements.
  std::optional<uint32_t> fixtures;
};

// Rules: `on <trigger> [in <modes>] -> <action> [-> <action>]`. Evaluated by
// the behaviour-selection thread (~100 Hz), never by the haptic thread.
// Events fire once per occurrence; conditions fire when they become true
// (edge, not level), so a rule does not re-fire every period while its
// condition holds.
struct ButtonEvent {        // a button or pedal of a device was pressed
  std::string device;       // "master" or "slave"
  uint32_t bit = 0;         // bit index in vfix_device_state.buttons
};
struct DoneEvent {          // a mode's behaviour reported VFIX_BEHAVIOR_DONE
  std::string mode;
};
struct TimerEvent {         // the scene has run this long (once)
  double t_s = 0;
};
enum class Quantity : uint8_t {
  kForce,     // |f| of `device`: the slave's measured force, the master's commanded one (N)
  kDistance,  // from `device`'s tool to the model `model` (m)
  kSpeed,     // |v| of `device`'s tool (m/s)
  kTime,      // s since the scene started
  kModeTime   // s since the current mode was entered
};
enum class Compare : uint8_t { kLess, kLessEqual, kGreater, kGreaterEqual };
struct Condition {
  Quantity quantity = Quantity::kForce;
  std::string device;  // kForce, kDistance, kSpeed
  std::string model;   // kDistance: a surface or curve name
  Compare compare = Compare::kGreater;
  double threshold = 0;  // SI
};
using Trigger = std::variant<ButtonEvent, DoneEvent, TimerEvent, Condition>;

struct SwitchAction {
  std::string mode;
};
struct StopAction {};
// Update a surface (and the curves lying on it) from the exploration data a
// mode gathered (paper section 3): registration runs on the modeler thread;
// the new model goes live between two ticks.
struct UpdateAction {
  std::string surface;
  std::vector<std::string> curves;
  std::string from_mode;
  // m, the ball probe's radius for the contact points x_EE - n r (or the
  // effective one `vfix explore calibrate` found).
  double probe_radius = 0.003;
  // N, the force sensor's constant offset, subtracted before the normal is
  // taken (vfix explore calibrate measures it too).
  double sensor_bias[3] = {0, 0, 0};
  // The registration method's name (core/register_method.hpp, a `live`
  // one); empty: kDefaultLiveMethod. A string because scene does not see
  // register; the DSL checks it against core's table.
  std::string method = {};
};
using Action = std::variant<SwitchAction, StopAction, UpdateAction>;

struct RuleSpec {
  Trigger trigger;
  std::vector<std::string> in_modes;  // empty: in every mode
  std::vector<Action> actions;        // in order, at least one
  SpecOrigin origin;
};

struct SceneSpec {
  // Directories scanned for plugins, after the default search path.
  std::vector<std::filesystem::path> plugin_dirs;
  double rate_hz = 1000;
  double ramp_s = 0.5;      // mode switch ramp
  double watchdog_s = 0;    // 0: the devices' own
  std::optional<DeviceSpec> master;  // required to run
  std::optional<DeviceSpec> slave;   // none: no slave
  // The script's `simulate` stand-ins: what `vfix run --simulate` runs in
  // place of master and slave (use_simulated_devices).
  std::optional<DeviceSpec> master_sim, slave_sim;
  std::vector<SurfaceSpec> surfaces;  // loaded in this order
  std::vector<CurveSpec> curves;      // after the surfaces
  std::vector<FixtureSpec> fixtures;
  std::vector<CompositionNode> nodes;
  std::vector<ModeSpec> modes;        // at least one to run
  std::string start_mode;             // a mode's name; empty: the first
  std::vector<RuleSpec> rules;
  // The files the scene was compiled from (the script and its includes),
  // for --watch.
  std::vector<std::filesystem::path> sources;
};

// `vfix run --simulate`: master and slave replaced by their stand-ins
// (SceneSpec::master_sim, slave_sim). Returns one line per replacement
// ("master: dvrk_mtm -> sim_master"); empty when the spec has none.
std::vector<std::string> use_simulated_devices(SceneSpec& spec);

}  // namespace vfix
