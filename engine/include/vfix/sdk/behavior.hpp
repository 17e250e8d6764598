// <vfix/sdk/behavior.hpp>: sdk::Behavior, a behaviour mode (the paper's
// TeleOp modes: what the master renders and the slave is commanded).
// Part of the vfix C++ plugin SDK: a plugin includes <vfix/sdk.hpp>, which
// includes every part.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>
#include <vfix/sdk/plugin_base.hpp>

#include <cstdint>
#include <span>

namespace vfix::sdk {

// ---------------------------------------------------------------------------
// Behaviours
// ---------------------------------------------------------------------------

// What a behaviour sees at one tick (vfix_behavior_input, as Eigen types).
struct BehaviorInput {
  double t;          // s, loop time
  double dt;         // s, loop period
  double t_entered;  // s, loop time of enter()
  uint32_t flags;    // VFIX_BEHAVIOR_*
  const vfix_device_state* master;  // never null
  const vfix_device_state* slave;   // null without a slave

  double t_mode() const noexcept { return t - t_entered; }  // s since enter()
  bool has_slave() const noexcept { return slave != nullptr; }
  bool master_silent() const noexcept { return (flags & VFIX_BEHAVIOR_MASTER_SILENT) != 0; }
  bool slave_silent() const noexcept { return (flags & VFIX_BEHAVIOR_SLAVE_SILENT) != 0; }
  Vec3 p_master_W() const noexcept { return as_vec3(master->p_WT); }  // m
  Vec3 v_master_W() const noexcept { return as_vec3(master->v_WT_W); }  // m/s
  Mat3 R_master_W() const noexcept { return as_mat3(master->R_WT); }
  // Slave state; zero without a slave.
  Vec3 p_slave_W() const noexcept { return slave ? Vec3(as_vec3(slave->p_WT)) : Vec3(Vec3::Zero()); }
  Vec3 v_slave_W() const noexcept { return slave ? Vec3(as_vec3(slave->v_WT_W)) : Vec3(Vec3::Zero()); }
  // measured_cf: the force the environment exerts on the slave's tool (N, W).
  Vec3 f_slave_W() const noexcept { return slave ? Vec3(as_vec3(slave->f_T_W)) : Vec3(Vec3::Zero()); }
};

// What a behaviour writes at one tick: a view on vfix_behavior_output.
class BehaviorOutput {
 public:
  explicit BehaviorOutput(vfix_behavior_output& out) noexcept : out_(out) {}

  // The master's elements: the scene's fixtures, preloaded by the host.
  std::span<vfix_vf_element> master_elements() noexcept {
    return {out_.master_elements, out_.master_count};
  }
  // Drop the fixtures (the master renders only what this behaviour adds).
  void clear_master_elements() noexcept { out_.master_count = 0; }
  // Append one element; false when the host's buffer is full.
  bool add_master_element(const vfix_vf_element& e) noexcept {
    if (out_.master_count >= out_.master_capacity) return false;
    out_.master_elements[out_.master_count++] = e;
    return true;
  }
  // A force on the master's tool, spatial (N, W), added to the rendered one.
  void set_master_force(const Vec3& f_W) noexcept { store(f_W, out_.master_f_W); }

  bool has_slave() const noexcept { return out_.slave != nullptr; }
  // The slave holds where it is (the host's preset).
  void slave_hold() noexcept {
    if (out_.slave != nullptr) out_.slave->mode = VFIX_CMD_NONE;
  }
  // Motion control: the slave goes to p_des (m, W) with a feed-forward velocity.
  void slave_servo_cp(const Vec3& p_des_W, const Vec3& v_des_W = Vec3::Zero()) noexcept {
    if (out_.slave == nullptr) return;
    out_.slave->mode = VFIX_CMD_SERVO_CP;
    store(p_des_W, out_.slave->p_des_WT);
    store(v_des_W, out_.slave->v_des_WT_W);
  }
  // Hybrid motion/force (the paper's Fig. 3): motion to p_des across n_d,
  // the probe applying f_des (N) along n_d (unit, W); admittance_gain
  // (m/(N*s)) 0 = the slave's default.
  void slave_admittance(const Vec3& p_des_W, const Vec3& v_des_W, const Vec3& n_d_W, double f_des,
                        double admittance_gain = 0.0) noexcept {
    if (out_.slave == nullptr) return;
    out_.slave->mode = VFIX_CMD_ADMITTANCE;
    store(p_des_W, out_.slave->p_des_WT);
    store(v_des_W, out_.slave->v_des_WT_W);
    store(n_d_W, out_.slave->n_d_W);
    out_.slave->f_des = f_des;
    out_.slave->admittance_gain = admittance_gain;
  }
  // Say the behaviour has finished (a scan's pattern is complete).
  void set_done() noexcept { out_.flags |= VFIX_BEHAVIOR_DONE; }

  vfix_behavior_output& raw() noexcept { return out_; }

 private:
  vfix_behavior_output& out_;
};

// What info() returns (see vfix_behavior_info in <vfix/abi.h>).
constexpr vfix_behavior_info behavior_info(double max_master_force, double max_slave_force,
                                           uint32_t max_master_elements = 0,
                                           double max_stiffness = 0, double max_damping = 0,
                                           uint32_t flags = 0) noexcept {
  vfix_behavior_info i{};
  i.struct_size = sizeof(vfix_behavior_info);
  i.flags = flags;
  i.max_master_force = max_master_force;
  i.max_slave_force = max_slave_force;
  i.max_master_elements = max_master_elements;
  i.max_stiffness = max_stiffness;
  i.max_damping = max_damping;
  return i;
}

class Behavior : public PluginBase {
 public:
  using PluginBase::PluginBase;
  // [haptic-thread] This behaviour becomes the active one (see
  // vfix_behavior_api.enter). Must not allocate, lock or block.
  virtual void enter(const BehaviorInput& in) { (void)in; }
  // [haptic-thread] One tick. Must not allocate, lock or block. An
  // exception is caught: the master then gets the preloaded fixtures only
  // and the slave holds.
  virtual void evaluate(const BehaviorInput& in, BehaviorOutput& out) = 0;
  // [thread-safe]
  virtual vfix_behavior_info info() const = 0;
};

}  // namespace vfix::sdk
