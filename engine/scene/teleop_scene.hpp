// The tick of a telemanipulation scene: read the master and the slave,
// evaluate the fixtures at the master's tool, render (Algorithm 1), command the
// master's force and the slave's motion.
//
// With a ModeSet the active behaviour plugin decides, from the fixtures'
// elements and both devices' states, what the master renders and what the
// slave is commanded (the paper's TeleOp, section 2); switches ramp (see
// mode_blend.hpp). Without one the scene runs the foundation's fixed
// behaviour: the master feels the fixtures, the slave follows its position.
// Everything the haptic thread touches is allocated before the loop starts.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "loop/haptic_loop.hpp"
#include "record/trial_sample.hpp"
#include "render/algorithm1.hpp"
#include "render/composition.hpp"
#include "scene/mode_blend.hpp"
#include "scene/trial_event.hpp"

namespace vfix {

namespace explore {
class ExplorationLog;
}

class ModeSet;
class Telemetry;

namespace plugin {
class DeviceInstance;
class FixtureInstance;
}  // namespace plugin
using plugin::DeviceInstance;
using plugin::FixtureInstance;

struct SceneOptions {
  // Elements one fixture may return per tick (the buffer is sized once).
  uint32_t max_elements_per_fixture = 8;
  // Elements a composition may return per tick in all.
  uint32_t max_elements = 64;
  // Silence after which a device is treated as lost; 0 = use the device's own.
  double watchdog_s = 0;
  // Elements a behaviour may add to the fixtures' per tick (at least; a
  // mode that declares more in its info gets what it declares).
  uint32_t max_behavior_elements = 16;
  // A device whose read or write fails on every tick, or that sends no
  // fresh sample (silent past its watchdog), for longer than this is
  // faulted (DeviceFault::kErrors, kLost): the main thread then recovers
  // it. Shorter silences only zero the force, as before.
  double fault_after_s = 2.0;
  // After a recovery the master's force ramps in from zero over this time
  // (with modes: the mode set's ramp time, the active mode re-entered).
  double recovery_ramp_s = 0.5;
};

// What a run of the scene measured. Written by the haptic thread, read after
// the loop has joined it.
struct SceneStats {
  uint64_t ticks = 0;
  uint64_t active_element_ticks = 0;  // ticks with at least one element
  uint64_t saturated_ticks = 0;
  uint64_t watchdog_trips = 0;        // transitions into "device silent"
  uint64_t watchdog_ticks = 0;        // ticks spent silent (zero force sent)
  uint64_t master_read_errors = 0, master_write_errors = 0;
  uint64_t slave_read_errors = 0, slave_write_errors = 0;
  double master_force_max = 0;        // N, |f_T_W| commanded
  double master_force_sum = 0;        // N, for the mean
  double slave_force_max = 0;         // N, |measured_cf|
  Vec3 master_p_final = Vec3::Zero(); // m
  Vec3 slave_p_final = Vec3::Zero();  // m
  double master_p_min_z = 0;          // m, lowest tool height seen
  // Behaviours (with a ModeSet)
  uint64_t mode_entries = 0;          // enter() calls, the first mode's included
  uint64_t ramp_ticks = 0;            // ticks spent blending two modes
  uint64_t behavior_rejected = 0;     // outputs refused for non-finite values
  double master_force_step_max = 0;   // N, largest |f(k) - f(k-1)| commanded to the master
  // Device faults (the error state) and recoveries from them
  uint64_t master_faults = 0, slave_faults = 0;  // transitions into the fault state
  uint64_t fault_ticks = 0;           // ticks with a device faulted (zero force, slave holds)
  uint64_t recoveries = 0;            // transitions of the scene out of it
  uint64_t recovery_ramp_ticks = 0;   // ticks of the force ramping back in
  double fault_force_max = 0;         // N, |f| commanded to the master while faulted (0)
  // Trial recording (set_trial_tap)
  uint64_t trial_samples_dropped = 0; // the tap refused a sample (its ring was full)
  uint64_t trial_events_dropped = 0;  // set_trial_event found its queue full
};

// One fixture leaf's part in one tick (TeleopScene::fixture_tick()).
struct FixtureTick {
  // N, W: the force its elements in the composed output render alone
  // (Algorithm 1 at this tick's tool, saturated at the master's limit as if
  // alone), before a behaviour adds to them; zero when not chosen.
  Vec3 f_W = Vec3::Zero();
  bool active = false;  // it returned any element this tick
  bool chosen = false;  // its elements are in the composed output
};

// A fixture leaf's totals over a scene's run (TeleopScene::fixture_stats()).
struct FixtureStats {
  uint64_t active_ticks = 0;  // ticks it returned any element (engaged)
  uint64_t chosen_ticks = 0;  // ticks its elements were in the composed output
  uint64_t inert_ticks = 0;   // chosen, and every element of it inert (no gain, no bias)
  double force_sum = 0;       // N, |FixtureTick::f_W| summed over the active ticks
  double force_max = 0;       // N, the largest of them
};

class TeleopScene final : public TickHandler {
 public:
  // [main] The instances must outlive the scene; devices must be active.
  // The fixtures are summed.
  TeleopScene(DeviceInstance& master, DeviceInstance* slave,
              std::vector<FixtureInstance*> fixtures, SceneOptions options = {});
  // [main] Any composition of fixtures (render/composition.hpp); it must
  // outlive the scene.
  TeleopScene(DeviceInstance& master, DeviceInstance* slave, render::Composition& fixtures,
              SceneOptions options = {});

  // [main, before the loop] Run the behaviours of `modes` (which must
  // outlive the scene); the scene starts in modes->requested().
  void set_modes(ModeSet* modes);

  // [main, before the loop] Publish each tick's telemetry (devices, master
  // force, mode) into `telemetry`, which must outlive the scene; null: none.
  void set_telemetry(Telemetry* telemetry) noexcept { telemetry_ = telemetry; }
  // [main, before the loop] Hand each tick's slave reading (pose, measured
  // force, active mode) to the exploration log's ring: the exploration data
  // set an update(...) registers from. Wait-free; null: none.
  void set_exploration_tap(explore::ExplorationLog* log) noexcept { exploration_ = log; }
  // [main, before the loop] Hand each tick's trial sample (docs/study.md, "A
  // trial's bag") to `tap`, which must outlive the scene; null: none. It
  // carries both devices, the slave's setpoint, the mode, the buttons, the
  // trial event set this tick and the force each fixture alone renders:
  // with a tap the fixtures' elements are stamped with their leaf
  // (Composition::evaluate's leaf_of) and each fixture's elements are
  // rendered alone (Algorithm 1, saturated at the master's limit as if
  // alone), before a behaviour adds to them (fixture_tick(), summed per
  // label). Fixture k of the sample is trial_fixture_labels()[k].
  void set_trial_tap(record::TrialTap* tap) noexcept { trial_tap_ = tap; }
  // [any, after construction] The fixtures a trial sample carries: the
  // composition's distinct leaf labels, in leaf order, the first
  // record::kMaxTrialFixtures of them (an unlabelled leaf has none).
  const std::vector<std::string>& trial_fixture_labels() const noexcept {
    return trial_labels_;
  }
  // [any] Distinct leaf labels past that limit: their forces are not recorded.
  uint32_t trial_fixtures_unrecorded() const noexcept { return trial_labels_over_; }
  // [haptic] The trial monitor's event of this tick: the next trial sample
  // (this tick's, when called before the scene's evaluate, else the next
  // tick's) carries it to /vfix/trial/event. Up to kTrialEventQueue events
  // wait, one per sample; more are dropped and counted
  // (SceneStats::trial_events_dropped). No allocation, no lock; without a
  // trial tap the events are dropped silently.
  void set_trial_event(TrialEvent event) noexcept;
  static constexpr uint32_t kTrialEventQueue = 8;
  // [haptic] Where a simulated operator sees its target now (W, m): the
  // next trial sample carries it to /vfix/operator/perceived. Without a call
  // a sample carries none (NaN).
  void set_trial_perceived(const Vec3& p_W) noexcept;

  // [haptic, before this scene's first tick] Take over from a scene that ran
  // until now (a reloaded script): the first mode ramps in from the old
  // scene's last master force and slave command instead of from zero, so the
  // operator's hand and the tissue feel no step at the swap.
  void hand_over_from(const TeleopScene& old) noexcept;

  void on_start() override;
  void read(const TickContext& ctx) noexcept override;
  void evaluate(const TickContext& ctx) noexcept override;
  void write(const TickContext& ctx) noexcept override;
  // After an engine invariant failed this tick (core/check.hpp): the master
  // gets no force (VFIX_CMD_NONE) and the slave holds (VFIX_CMD_NONE), sent
  // at once; the loop then stops.
  void fail_safe(const TickContext& ctx) noexcept override;

  // [main, after the loop] What the run measured.
  const SceneStats& stats() const noexcept { return stats_; }
  // [haptic, or main after the loop] This tick's part of each fixture leaf,
  // by leaf index (composition().leaf_label(i)): computed every tick, sized
  // at construction.
  std::span<const FixtureTick> fixture_tick() const noexcept { return fixture_tick_; }
  // [main, after the loop] Each fixture leaf's totals, by leaf index.
  std::span<const FixtureStats> fixture_stats() const noexcept { return fixture_stats_; }
  // [any] The fixtures' composition (its leaves, its priorities' counters).
  const render::Composition& composition() const noexcept { return *fixtures_; }
  // [haptic, or main after the loop] This tick's device states (after read)
  // and commands (after evaluate): what a closed-loop test records.
  const vfix_device_state& master_state() const noexcept { return master_state_; }
  const vfix_device_state& slave_state() const noexcept { return slave_state_; }
  const vfix_device_command& master_command() const noexcept { return master_cmd_; }
  const vfix_device_command& slave_command() const noexcept { return slave_cmd_; }
  double master_force_limit() const noexcept { return master_max_force_; }
  // [haptic] A device is faulted: the master gets zero force, the slave holds.
  bool faulted() const noexcept { return faulted_; }

 private:
  bool silent(const vfix_device_state& s, double t, double watchdog) const noexcept;
  // The error state's bookkeeping for one device at one tick (haptic).
  struct FaultWatch {
    double last_read_ok = 0, last_write_ok = 0, last_fresh = 0;  // s, loop time
    bool faulted = false;
  };
  void watch_read(DeviceInstance& d, vfix_rw_status r, bool silent, double t,
                  FaultWatch& w) noexcept;
  void watch_write(DeviceInstance& d, vfix_rw_status r, double t, FaultWatch& w) noexcept;
  void update_fault_state(double t) noexcept;
  // The master's force scaled by the recovery ramp (1 outside it).
  double recovery_weight(double t) noexcept;

  void init(const SceneOptions& options);
  void evaluate_fixed(const TickContext& ctx, const render::RenderResult& r) noexcept;
  void evaluate_modes(const TickContext& ctx) noexcept;
  // One behaviour's tick: output preset, evaluated, checked, rendered.
  // `rendered` (may be null): what the master force is made of, for servo_ci.
  struct Rendered {
    uint32_t count = 0;   // elements in the buffer
    bool exact = false;   // the force is exactly their sum (no extra force, none dropped)
  };
  Vec3 run_behavior(uint32_t mode, const vfix_behavior_input& in, vfix_vf_element* buffer,
                    uint32_t fixture_count, vfix_device_command& slave_cmd, uint32_t* flags,
                    Rendered* rendered = nullptr) noexcept;
  // The fixtures `mode` renders into `buffer`; how many elements. `stamps`:
  // null, or the leaf of each (fixture_capacity_ entries). `observe`: this
  // is the tick's evaluation (Composition::evaluate_observed).
  uint32_t evaluate_fixtures(uint32_t mode, vfix_vf_element* buffer,
                             uint16_t* stamps = nullptr, bool observe = false) noexcept;
  void publish_telemetry(const TickContext& ctx) noexcept;
  // Every tick: each fixture's part from this tick's stamped elements
  // (before a behaviour changes them) into fixture_tick_ and fixture_stats_;
  // with a trial tap also into trial_.fixture_f.
  void attribute_fixtures(const vfix_vf_element* elements, uint32_t count) noexcept;
  void push_trial_sample(const TickContext& ctx) noexcept;
  // The master's command: servo_cf, or for a master that renders
  // impedances itself (VFIX_CMD_SERVO_CI) the elements and the force
  // together; `exact` (not saturated, elements are the whole force).
  void commit_master(const Vec3& f, bool saturated, const vfix_vf_element* elements = nullptr,
                     uint32_t count = 0, bool exact = false) noexcept;

  DeviceInstance& master_;
  DeviceInstance* slave_;
  std::unique_ptr<render::Composition> owned_;  // the sum, for the vector form
  render::Composition* fixtures_;
  std::vector<vfix_vf_element> elements_;  // preallocated
  uint32_t element_count_ = 0;
  uint32_t fixture_capacity_ = 1;       // elements_[0, fixture_capacity_) for the fixtures
  uint32_t max_behavior_elements_ = 0;

  double master_max_force_ = 0;
  bool master_takes_ci_ = false;  // the master declares VFIX_CMD_SERVO_CI
  double master_watchdog_ = 0, slave_watchdog_ = 0;
  bool master_silent_ = false, slave_silent_ = false;
  // The error state (see DeviceInstance: the fault is its atomic gate).
  double fault_after_s_ = 2.0, recovery_ramp_s_ = 0.5;
  FaultWatch master_watch_, slave_watch_;
  bool faulted_ = false;           // a device is faulted this tick
  bool recovery_ramp_ = false;     // the force ramps back in since recovered_at_
  double recovered_at_ = 0;

  vfix_device_state master_state_{};
  vfix_device_state slave_state_{};
  vfix_device_command master_cmd_{};
  vfix_device_command slave_cmd_{};
  SceneStats stats_;

  // Behaviours: preallocated in set_modes.
  ModeSet* modes_ = nullptr;
  uint32_t fixture_count_ = 0;                 // elements the fixtures gave this tick
  std::vector<vfix_vf_element> prev_elements_; // the fading mode's buffer
  uint32_t active_ = ~0u, previous_ = ~0u;     // ~0u: none (zero force, slave holds)
  double t_entered_ = 0, ramp_start_ = 0;
  bool ramping_ = false;
  scene::SlaveAtSwitch slave_at_switch_;
  vfix_device_command next_cmd_{}, prev_cmd_{};
  Vec3 last_master_f_ = Vec3::Zero();
  bool have_last_master_f_ = false;
  vfix_fixture_input fixture_in_{};            // this tick's, for the modes' subtrees

  // Hand-over from a previous scene (hand_over_from).
  bool handed_over_ = false;
  Vec3 handover_f_ = Vec3::Zero();
  vfix_device_command handover_cmd_{};

  Telemetry* telemetry_ = nullptr;
  explore::ExplorationLog* exploration_ = nullptr;

  // Trial recording (set_trial_tap).
  record::TrialTap* trial_tap_ = nullptr;
  std::vector<std::string> trial_labels_;
  uint32_t trial_labels_over_ = 0;
  std::vector<uint8_t> leaf_slot_;      // leaf index -> fixture slot, kNoSlot: none
  static constexpr uint8_t kNoSlot = 0xff;
  std::vector<uint16_t> leaf_of_;       // stamps, aligned with elements_[0, fixture_capacity_)
  // Per fixture leaf, sized in init (attribute_fixtures).
  std::vector<FixtureTick> fixture_tick_;
  std::vector<FixtureStats> fixture_stats_;
  std::vector<uint8_t> leaf_live_;      // this tick: a non-inert element of the leaf was chosen
  record::TrialSample trial_{};         // this tick's, filled as the tick goes
  std::array<TrialEvent, kTrialEventQueue> trial_events_{};
  uint32_t trial_event_head_ = 0, trial_event_count_ = 0;
  Vec3 trial_perceived_ = Vec3::Zero();
  bool trial_has_perceived_ = false;
};

}  // namespace vfix
