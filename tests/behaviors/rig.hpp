// A complete simulated telemanipulation for closed-loop tests of the
// behaviours: the built plugins (sim_master with its scripted operator,
// sim_slave on the deformed phantom, fixtures, behaviours) through the real
// loader, the engine's TeleopScene and ModeSet, stepped in simulated time
// (the devices take the loop's time from read(), so 20 s of telemanipulation
// run in well under a second and the result does not depend on the machine).
//
// Models: "surface" is the a-priori phantom (what the fixtures and the
// behaviours know), "tissue" the deformed phantom (the ground truth the
// slave touches), both in mm as shipped.
#pragma once

#include "loop/tick.hpp"
#include "model/model_library.hpp"
#include "plugin/behavior_instance.hpp"
#include "plugin/device_instance.hpp"
#include "plugin/fixture_instance.hpp"
#include "plugin/host.hpp"
#include "plugin/params.hpp"
#include "plugin/registry.hpp"
#include "render/composition.hpp"
#include "scene/mode_set.hpp"
#include "scene/teleop_scene.hpp"

#include <vfix/abi.h>
#include <vfix/frames.hpp>

#include <gtest/gtest.h>

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vfix::behtest {

// What one tick did, as a test looks at it.
struct Sample {
  double t = 0;
  Vec3 p_master = Vec3::Zero(), p_slave = Vec3::Zero();
  Vec3 f_master_cmd = Vec3::Zero();  // N, commanded to the master
  Vec3 f_slave_meas = Vec3::Zero();  // N, slave's measured_cf
  uint32_t slave_mode = 0;
  double f_des = 0;
  uint32_t active_mode = ModeSet::kNone;
};

class Rig {
 public:
  // Loads the models and scans the built plugins.
  Rig();

  // Plugins with "param=value unit" assignments (ParamSet syntax). Call in
  // any order before start(); behaviours become modes in the order added.
  void master(std::vector<std::string> sets = {});
  void slave(std::vector<std::string> sets = {});
  void fixture(const std::string& name, std::vector<std::string> sets = {});
  void behavior(const std::string& name, std::vector<std::string> sets = {});

  // Builds the scene (fixtures by priority, as the demo), configures and
  // activates the devices, primes the scene. ramp_s: the mode ramp.
  void start(double ramp_s = 0.5, double rate_hz = 1000);

  // Runs `seconds` of ticks, calling `each` after every tick.
  void run(double seconds, const std::function<void(const Sample&)>& each = {});
  // The ModeSet, to request switches between run() calls.
  ModeSet& modes() { return *modes_; }
  TeleopScene& scene() { return *scene_; }
  double t() const { return t_; }

  model::ModelLibrary models;
  plugin::Host host;
  plugin::Registry registry;

 private:
  plugin::ParamSet params_for(vfix_kind kind, const std::string& name,
                              const std::vector<std::string>& sets);

  std::optional<plugin::DeviceInstance> master_, slave_;
  std::deque<plugin::FixtureInstance> fixtures_;
  std::deque<plugin::BehaviorInstance> behaviors_;
  render::Composition composition_;
  std::unique_ptr<ModeSet> modes_;
  std::vector<plugin::BehaviorInstance*> pending_modes_;
  std::unique_ptr<TeleopScene> scene_;
  double dt_ = 0.001, t_ = 0;
  uint64_t index_ = 0;
};

// The outward normal of the tissue (ground truth) nearest to p, and the
// signed distance there.
struct TruthPoint {
  Vec3 n = Vec3::UnitZ();
  Vec3 p = Vec3::Zero();
  double signed_distance = 0;
};
TruthPoint tissue_at(const Rig& rig, const Vec3& p);

}  // namespace vfix::behtest
