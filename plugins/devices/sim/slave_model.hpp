// The simulated slave: a Cartesian stage carrying a force sensor and a
// ball probe, its mid-level controller, and the environment it touches.
// Thread: haptic (no allocation after construction).
#pragma once

#include "sim/cartesian_stage.hpp"
#include "sim/force_sensor.hpp"
#include "sim/plane_contact.hpp"
#include "sim/slave_mlc.hpp"

#include <vfix/frames.hpp>

#include <cstdint>

namespace vfix::simdev {

struct SlaveModelParams {
  StageParams stage;
  MlcGains mlc;
  PlaneEnvironment environment;
  double probe_radius = 0.0;           // m
  Vec3 sensor_bias_W = Vec3::Zero();   // N
  double sensor_noise_std = 0.0;       // N, per axis
};

class SlaveModel {
 public:
  explicit SlaveModel(uint64_t seed) noexcept : sensor_(seed) {}

  // Time zero: at rest at p_WT.
  void start(const Vec3& p_WT) noexcept;

  // Advance to tau_end with cmd held, in substeps of at most 0.1 ms; the
  // controller runs every substep on the current sensor reading. With
  // motors off the stage coasts and the command is ignored.
  void advance_to(double tau_end, const SlaveCommand& cmd, bool motors_on,
                  const SlaveModelParams& p) noexcept;

  // Take the sensor's next sample (once per host read).
  void sample_sensor(const SlaveModelParams& p) noexcept { sensor_.draw(p.sensor_noise_std); }

  double tau() const noexcept { return tau_; }
  const CartesianStage& stage() const noexcept { return stage_; }
  ContactState contact(const SlaveModelParams& p) const noexcept {
    return ball_plane_contact(p.environment, p.probe_radius, stage_.p_WT(), stage_.v_WT_W());
  }
  // What the sensor reads now: the environment's force on the probe.
  Vec3 measured_force_W(const SlaveModelParams& p) const noexcept {
    return sensor_.reading(contact(p).f_W, p.sensor_bias_W);
  }

 private:
  CartesianStage stage_;
  ForceSensor sensor_;
  double tau_ = 0.0;
};

}  // namespace vfix::simdev
