// What the behaviour checks share: one tick's input laid out as the engine
// lays it out (TeleopScene::run_behavior: master and slave states, flags,
// t_entered) and its output preset as the engine presets it (the scene's
// fixture elements preloaded, the slave command NONE, master_f_W zero), a
// sentinel element past the capacity, and what the tick returned.
// Child-process code.
#pragma once

#include <vfix/abi.h>

#include <cstdint>
#include <string>
#include <vector>

#include "conform/reference.hpp"
#include "conform/subject.hpp"

namespace vfix::conform {

// The most fixture elements preloaded into a behaviour's output: a wall
// (the plane through the origin probe, normal +z, 500 N/m) and a centring
// spring (100 N/m about the origin probe, 5 mm deadband), both continuous
// in the master's position.
inline constexpr uint32_t kMaxPreload = 2;
inline constexpr double kPreloadStiffness = 500.0;  // N/m, the stiffest preloaded spring

// One tick's facts.
struct BehaviorSample {
  double t = 0;                   // s
  uint32_t flags = 0;             // VFIX_BEHAVIOR_* (NO_SLAVE: no slave state)
  Vec3 p_m = Vec3::Zero(), v_m = Vec3::Zero();  // master tool, m and m/s
  Vec3 p_s = Vec3::Zero(), v_s = Vec3::Zero();  // slave tool
  Vec3 f_s = Vec3::Zero();        // slave measured_cf, N
  uint32_t preload = kMaxPreload; // fixture elements preloaded
};

class BehaviorRig {
 public:
  // Room for kMaxPreload + info.max_master_elements (at most 256 more).
  BehaviorRig(const vfix_behavior_info& info, const Vec3& origin_probe);

  // Lays out the input for `s` and presets the output (t_entered: the last
  // enter's time).
  void prepare(const BehaviorSample& s) noexcept;
  // [haptic-thread] enter() at the prepared input (its t becomes t_entered).
  void enter(const Instance& b) noexcept;
  // [haptic-thread] evaluate() on the prepared input and output.
  void evaluate(const Instance& b) noexcept;
  // prepare, then enter when `enter_first`, then evaluate.
  void tick(const Instance& b, const BehaviorSample& s, bool enter_first) noexcept;

  const vfix_behavior_input& input() const noexcept { return in_; }
  const vfix_behavior_output& out() const noexcept { return out_; }
  // The slave command; null without a slave.
  const vfix_device_command* slave() const noexcept { return out_.slave; }
  Vec3 master_f() const noexcept { return Vec3(out_.master_f_W[0], out_.master_f_W[1], out_.master_f_W[2]); }
  const vfix_vf_element& element(uint32_t i) const noexcept { return elements_[i]; }
  uint32_t capacity() const noexcept { return capacity_; }
  uint32_t preloaded() const noexcept { return preloaded_; }
  // True when element i is, bit for bit, the preloaded one at i (the
  // behaviour kept it).
  bool kept(uint32_t i) const noexcept;
  // The sentinel past the capacity is untouched.
  bool sentinel_intact() const noexcept;
  // Algorithm 1 on the elements (count clamped to the capacity), with a
  // limit too large to saturate, plus master_f_W: what the hand feels.
  Vec3 felt_force() const noexcept;
  // The tick's output as bytes: count, elements, master_f_W, flags and the
  // slave command.
  std::string bytes() const;

 private:
  vfix_device_state master_{}, slave_{};
  vfix_behavior_input in_{};
  std::vector<vfix_vf_element> elements_;  // capacity_ + the sentinel
  std::vector<vfix_vf_element> preload_;   // what prepare() preloaded
  vfix_device_command cmd_{};
  vfix_behavior_output out_{};
  vfix_vf_element sentinel_{};
  uint32_t capacity_ = 0, preloaded_ = 0;
  double t_entered_ = 0;
  Vec3 origin_probe_;
};

// The behaviour declares VFIX_BEHAVIOR_NEEDS_SLAVE.
bool needs_slave(const Instance& b);

// Every number of the command that its mode uses is finite, the mode is
// one a behaviour may command, an admittance n_d is unit or zero and its
// gain >= 0; empty, or what is wrong.
std::string slave_command_problem(const vfix_device_command& c);
// What is wrong with the rig's last output (a count past the capacity, a
// non-finite master force or element, slave_command_problem), or empty.
std::string behavior_output_problem(const BehaviorRig& rig);
// "master at (x, y, z) mm, slave at ... reading 2.1 N, slave silent"
std::string describe_tick(const BehaviorSample& s);

// "NONE", "SERVO_CP", "ADMITTANCE", or the number.
std::string mode_name(uint32_t mode);

}  // namespace vfix::conform
