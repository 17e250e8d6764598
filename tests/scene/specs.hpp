// SceneSpecs written by hand for the builder's and the swap's tests: what a
// script would compile to, on the simulated devices and the shipped
// phantom ("surface", the a-priori model; "tissue", the deformed one the
// simulated slave touches; "path", the ablation path on the surface).
#pragma once

#include <string>
#include <vector>

#include <vfix/abi.h>

#include "scene/scene_spec.hpp"

namespace vfix::scenetest {

inline SpecOrigin at(uint32_t line, uint32_t column = 1) {
  return SpecOrigin{"test.vfx", line, column};
}

inline ParamValue real(std::string name, double v, uint32_t line = 0) {
  ParamValue p;
  p.name = std::move(name);
  p.type = VFIX_PARAM_REAL;
  p.number = v;
  if (line > 0) p.origin = at(line, 20);
  return p;
}

inline ParamValue integer(std::string name, int64_t v) {
  ParamValue p;
  p.name = std::move(name);
  p.type = VFIX_PARAM_INT;
  p.number = static_cast<double>(v);
  return p;
}

inline ParamValue vec(std::string name, double x, double y, double z) {
  ParamValue p;
  p.name = std::move(name);
  p.type = VFIX_PARAM_VEC3;
  p.vec = {x, y, z};
  return p;
}

inline ParamValue text(std::string name, std::string v, uint32_t type = VFIX_PARAM_STRING) {
  ParamValue p;
  p.name = std::move(name);
  p.type = type;
  p.text = std::move(v);
  return p;
}

inline PluginSpec plugin(std::string name, std::vector<ParamValue> params, SpecOrigin origin) {
  return PluginSpec{std::move(name), std::move(params), std::move(origin)};
}

// Devices, models and a fixture: the master strokes a line on the phantom
// with surface following at `normal_force`; the slave sits on the tissue.
inline SceneSpec base_spec(double normal_force = 0.7) {
  SceneSpec s;
  s.ramp_s = 0.5;
  s.master = DeviceSpec{
      "master", plugin("sim_master",
                       {text("trajectory", "line"), vec("point_a", 0.020, 0.030, 0.013),
                        vec("point_b", 0.040, 0.030, 0.013), real("period", 6)},
                       at(3))};
  s.slave = DeviceSpec{"slave", plugin("sim_slave",
                                       {text("environment", "tissue", VFIX_PARAM_MODEL),
                                        vec("initial_position", 0.030, 0.030, 0.016)},
                                       at(4))};
  SurfaceSpec surface;
  surface.name = "surface";
  surface.source.path = std::string(VFIX_ASSETS_DIR) + "/phantom.stl";
  surface.origin = at(1);
  SurfaceSpec tissue;
  tissue.name = "tissue";
  tissue.source.path = std::string(VFIX_ASSETS_DIR) + "/phantom-deformed.ply";
  tissue.origin = at(2);
  s.surfaces = {surface, tissue};
  s.fixtures.push_back(FixtureSpec{
      "on_surface",
      plugin("surface_following", {text("surface", "surface", VFIX_PARAM_MODEL),
                                   real("normal_force", normal_force, 6)},
             at(6))});
  CompositionNode leaf;
  leaf.op = CompositionNode::Op::kFixture;
  leaf.fixture = 0;
  leaf.origin = at(6, 22);
  s.nodes.push_back(leaf);
  return s;
}

// base_spec plus the curve, curve following, priority(on_path, on_surface)
// and three modes: follow (the priority), scan (no fixtures), free (the
// surface alone); start in `start`.
inline SceneSpec demo_spec(const std::string& start = "follow") {
  SceneSpec s = base_spec();
  CurveSpec path;
  path.name = "path";
  path.source.path = std::string(VFIX_ASSETS_DIR) + "/ablation-path.csv";
  path.source.on_surface = "surface";
  path.origin = at(2, 30);
  s.curves.push_back(path);
  s.fixtures.push_back(FixtureSpec{
      "on_path", plugin("curve_following", {text("curve", "path", VFIX_PARAM_CURVE)}, at(7))});
  CompositionNode path_leaf;
  path_leaf.op = CompositionNode::Op::kFixture;
  path_leaf.fixture = 1;
  path_leaf.origin = at(7, 22);
  s.nodes.push_back(path_leaf);  // node 1
  CompositionNode guide;
  guide.op = CompositionNode::Op::kPriority;
  guide.children = {1, 0};
  guide.origin = at(8, 22);
  s.nodes.push_back(guide);  // node 2
  s.modes.push_back(ModeSpec{
      "follow",
      plugin("model_mediated", {text("surface", "surface", VFIX_PARAM_MODEL)}, at(10)), 2u});
  s.modes.push_back(ModeSpec{
      "scan",
      plugin("autonomous_scan",
             {text("surface", "surface", VFIX_PARAM_MODEL), real("width", 0.004),
              real("height", 0.002)},
             at(11)),
      std::nullopt});
  s.modes.push_back(ModeSpec{"free", plugin("position_following", {}, at(12)), 0u});
  s.start_mode = start;
  return s;
}

}  // namespace vfix::scenetest
