// sim_slave: a simulated Cartesian slave (in the role of the paper's
// Vanderbilt XYZ robot) with a force-sensing ball probe, touching a rigid
// plane. It takes servo_cp and the admittance command of the paper's
// slave MLC, and reports the stage's pose and the sensor's force.
#include "sim/device_io.hpp"
#include "sim/slave_model.hpp"

#include <vfix/sdk.hpp>

#include <atomic>
#include <cmath>
#include <cstddef>

namespace {

using vfix::Vec3;
namespace sdk = vfix::sdk;
namespace sim = vfix::simdev;

class SimSlave final : public sdk::Device {
 public:
  static constexpr const char* kName = "sim_slave";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "A simulated Cartesian slave with a force-sensing ball probe and a rigid plane.";
  static constexpr auto kParams = sdk::schema(
      // Carriage, sensor and probe of a small ball-screw XYZ stage.
      sdk::real("mass", "kg", 2, 0.2, 20, "Moving mass of the stage."),
      sdk::real("damping", "N*s/m", 20, 0, 1000, "Viscous friction of guides and screws."),
      // About 20 Hz of position bandwidth, damping ratio 0.7, for 2 kg:
      // kp = m w^2, kd = 2 zeta m w; a stiff industrial axis.
      sdk::real("kp", "N/m", 3e4, 0, 2e5, "Low-level position gain."),
      sdk::real("kd", "N*s/m", 350, 0, 1000, "Low-level velocity gain."),
      sdk::real("max_force", "N", 20, 0, 200, "Motor force limit (norm)."),
      // Exploration moves at mm/s; a few cm/s bounds a runaway command.
      sdk::real("velocity_limit", "m/s", 0.05, 0.001, 1, "Bound on the commanded speed."),
      sdk::real("rr_gain", "1/s", 20, 0, 200, "Resolved-rates gain: velocity per metre of error."),
      sdk::vec3("plane_point", "m", 0, 0, 0, -10, 10, "A point on the environment's surface."),
      sdk::vec3("plane_normal", "", 0, 0, 1, -1, 1,
                "Out of the material; normalised, zero removes the plane."),
      // A rigid surface seen through sensor and probe compliance.
      sdk::real("contact_stiffness", "N/m", 1e4, 0, 1e6, "Penalty stiffness of the contact."),
      sdk::real("contact_damping", "N*s/m", 10, 0, 1000, "Penalty damping of the contact."),
      sdk::real("probe_radius", "m", 0.003, 0, 0.05, "Radius of the ball probe."),
      sdk::vec3("sensor_bias", "N", 0, 0, 0, -10, 10, "Constant offset of the force reading."),
      // An ATI Nano17 resolves a few mN.
      sdk::real("sensor_noise", "N", 0.005, 0, 1, "Standard deviation of the reading, per axis."),
      sdk::vec3("initial_position", "m", 0, 0, 0.01, -10, 10, "Where the probe's centre starts.",
                0),
      sdk::integer("seed", 1, 0, 4294967295.0, "Seed of the sensor noise."));
  static constexpr uint32_t kMass = sdk::index_of(kParams, "mass");
  static constexpr uint32_t kDamping = sdk::index_of(kParams, "damping");
  static constexpr uint32_t kKp = sdk::index_of(kParams, "kp");
  static constexpr uint32_t kKd = sdk::index_of(kParams, "kd");
  static constexpr uint32_t kMaxForce = sdk::index_of(kParams, "max_force");
  static constexpr uint32_t kVelocityLimit = sdk::index_of(kParams, "velocity_limit");
  static constexpr uint32_t kRrGain = sdk::index_of(kParams, "rr_gain");
  static constexpr uint32_t kPlanePoint = sdk::index_of(kParams, "plane_point");
  static constexpr uint32_t kPlaneNormal = sdk::index_of(kParams, "plane_normal");
  static constexpr uint32_t kContactStiffness = sdk::index_of(kParams, "contact_stiffness");
  static constexpr uint32_t kContactDamping = sdk::index_of(kParams, "contact_damping");
  static constexpr uint32_t kProbeRadius = sdk::index_of(kParams, "probe_radius");
  static constexpr uint32_t kSensorBias = sdk::index_of(kParams, "sensor_bias");
  static constexpr uint32_t kSensorNoise = sdk::index_of(kParams, "sensor_noise");
  static constexpr uint32_t kInitialPosition = sdk::index_of(kParams, "initial_position");
  static constexpr uint32_t kSeed = sdk::index_of(kParams, "seed");

  explicit SimSlave(const sdk::Context& ctx)
      : Device(ctx), model_(static_cast<uint64_t>(params().number(kSeed))) {}

  // Every lifecycle change voids the last command, so an old target is
  // not chased after a re-activation.
  void activate() override { epoch_.fetch_add(1, std::memory_order_acq_rel); }
  void deactivate() override { epoch_.fetch_add(1, std::memory_order_acq_rel); }

  vfix_rw_status read(double t, vfix_device_state& out) override {
    if (!std::isfinite(t)) return VFIX_RW_ERROR;
    const sim::SlaveModelParams p = load_params();
    if (!started_) {
      t0_ = t;
      t_last_ = t;
      model_.start(params().vector(kInitialPosition));
      started_ = true;
    }
    vfix_rw_status status = VFIX_RW_OK;
    if (t < t_last_) {
      status = VFIX_RW_ERROR;
    } else {
      // Motors are on only while active; inactive and deactivated the
      // stage coasts, which leaves no force on the tissue it may touch.
      const bool active = lifecycle() == sdk::Lifecycle::kActive;
      const bool armed = active && cmd_epoch_ == epoch_.load(std::memory_order_acquire);
      model_.advance_to(t - t0_, armed ? cmd_ : sim::SlaveCommand{}, active, p);
      t_last_ = t;
      model_.sample_sensor(p);
    }

    vfix_device_state s{};
    s.struct_size = sizeof(s);
    s.valid = VFIX_MEASURED_CP | VFIX_MEASURED_CV | VFIX_MEASURED_CF;
    s.t_sample = t_last_;
    vfix::store(model_.stage().p_WT(), s.p_WT);
    vfix::store_identity(s.R_WT);  // an XYZ stage does not rotate its tool
    vfix::store(model_.stage().v_WT_W(), s.v_WT_W);
    vfix::store(model_.measured_force_W(p), s.f_T_W);
    s.operating_state = lifecycle() == sdk::Lifecycle::kActive ? VFIX_OPSTATE_ENABLED
                                                                : VFIX_OPSTATE_DISABLED;
    s.is_homed = 1;
    if (!sim::deliver_state(s, out)) return VFIX_RW_ERROR;
    return status;
  }

  vfix_rw_status write(double, const vfix_device_command& cmd) override {
    cmd_epoch_ = epoch_.load(std::memory_order_acquire);
    cmd_ = sim::SlaveCommand{};  // anything refused below stops the stage
    if (!sim::command_covers(cmd, offsetof(vfix_device_command, admittance_gain) +
                                      sizeof(vfix_device_command::admittance_gain))) {
      return VFIX_RW_ERROR;
    }
    sim::SlaveCommand c;
    c.p_des_W = vfix::as_vec3(cmd.p_des_WT);
    c.v_ff_W = vfix::as_vec3(cmd.v_des_WT_W);
    switch (cmd.mode) {
      case VFIX_CMD_NONE:
        return VFIX_RW_OK;
      case VFIX_CMD_SERVO_CP:
        // R_des_WT is ignored: the stage has no rotational axes.
        if (!c.p_des_W.allFinite() || !c.v_ff_W.allFinite()) return VFIX_RW_ERROR;
        c.mode = sim::SlaveMode::kServoCp;
        break;
      case VFIX_CMD_ADMITTANCE: {
        const Vec3 n = vfix::as_vec3(cmd.n_d_W);
        if (!c.p_des_W.allFinite() || !c.v_ff_W.allFinite() || !n.allFinite() ||
            !std::isfinite(cmd.f_des) || !std::isfinite(cmd.admittance_gain) ||
            cmd.admittance_gain < 0.0) {
          return VFIX_RW_ERROR;
        }
        c.mode = sim::SlaveMode::kAdmittance;
        c.n_d_W = sim::unit_or_zero(n);
        c.f_des = cmd.f_des;
        c.admittance_gain = cmd.admittance_gain;
        break;
      }
      default:
        return VFIX_RW_ERROR;
    }
    cmd_ = c;
    return VFIX_RW_OK;
  }

  vfix_device_info info() const override {
    vfix_device_info i{};
    i.struct_size = sizeof(i);
    i.role = VFIX_ROLE_SLAVE;
    i.command_modes = VFIX_CMD_SERVO_CP | VFIX_CMD_ADMITTANCE;
    i.max_force = params().number(kMaxForce);
    i.watchdog = 0.030;
    return i;
  }

 private:
  sim::SlaveModelParams load_params() const noexcept {
    const sdk::Params& q = params();
    sim::SlaveModelParams p;
    p.stage.mass = q.number(kMass);
    p.stage.damping = q.number(kDamping);
    p.stage.kp = q.number(kKp);
    p.stage.kd = q.number(kKd);
    p.stage.max_force = q.number(kMaxForce);
    p.mlc.rr_gain = q.number(kRrGain);
    p.mlc.velocity_limit = q.number(kVelocityLimit);
    p.environment.point_W = q.vector(kPlanePoint);
    p.environment.normal_W = q.vector(kPlaneNormal);
    p.environment.stiffness = q.number(kContactStiffness);
    p.environment.damping = q.number(kContactDamping);
    p.probe_radius = q.number(kProbeRadius);
    p.sensor_bias_W = q.vector(kSensorBias);
    p.sensor_noise_std = q.number(kSensorNoise);
    return p;
  }

  sim::SlaveModel model_;
  std::atomic<uint32_t> epoch_{0};
  // Haptic-thread state.
  bool started_ = false;
  double t0_ = 0.0;
  double t_last_ = 0.0;
  uint32_t cmd_epoch_ = ~0u;
  sim::SlaveCommand cmd_;
};

}  // namespace

VFIX_DEVICE_PLUGIN(SimSlave)
