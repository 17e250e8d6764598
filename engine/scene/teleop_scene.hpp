// The tick of a telemanipulation scene: read the master and the slave,
// evaluate the fixtures at the master's tool, render (Algorithm 1), command the
// master's force and the slave's motion.
//
// This is the foundation's fixed behaviour (position following with master
// fixtures); behaviour plugins replace the evaluate step later. Everything
// the haptic thread touches is allocated in the constructor.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>

#include <cstdint>
#include <memory>
#include <vector>

#include "loop/haptic_loop.hpp"
#include "render/composition.hpp"

namespace vfix {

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

  void on_start() override;
  void read(const TickContext& ctx) noexcept override;
  void evaluate(const TickContext& ctx) noexcept override;
  void write(const TickContext& ctx) noexcept override;

  // [main, after the loop] What the run measured.
  const SceneStats& stats() const noexcept { return stats_; }
  double master_force_limit() const noexcept { return master_max_force_; }

 private:
  bool silent(const vfix_device_state& s, double t, double watchdog) const noexcept;

  void init(const SceneOptions& options);

  DeviceInstance& master_;
  DeviceInstance* slave_;
  std::unique_ptr<render::Composition> owned_;  // the sum, for the vector form
  render::Composition* fixtures_;
  std::vector<vfix_vf_element> elements_;  // preallocated
  uint32_t element_count_ = 0;

  double master_max_force_ = 0;
  double master_watchdog_ = 0, slave_watchdog_ = 0;
  bool master_silent_ = false, slave_silent_ = false;

  vfix_device_state master_state_{};
  vfix_device_state slave_state_{};
  vfix_device_command master_cmd_{};
  vfix_device_command slave_cmd_{};
  SceneStats stats_;
};

}  // namespace vfix
