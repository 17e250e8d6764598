// sim_master: a simulated master arm (in the role of a dVRK MTM) moved by a
// scripted operator, so that every scene runs without hardware. It takes
// servo_cf like the real arm's spatial/servo_cf and reports what the real
// one does: measured_cp, measured_cv and the hand's force as measured_cf.
#include "sim/master_arm.hpp"
#include "sim/trajectory.hpp"

#include <vfix/sdk.hpp>
#include <vfix/struct_size.hpp>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <string>

namespace {

using vfix::Vec3;
namespace sdk = vfix::sdk;
namespace sim = vfix::sim;

class SimMaster final : public sdk::Device {
 public:
  static constexpr const char* kName = "sim_master";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription =
      "A simulated master arm (point mass) moved by a scripted operator's hand.";
  static constexpr auto kParams = sdk::schema(
      // The MTM is built light for transparency: its apparent mass at the
      // handle is of the order of a few hundred grams.
      sdk::real("mass", "kg", 0.25, 0.05, 5, "Apparent mass of the arm at the handle."),
      // Back-drive friction of a capstan-driven arm is small; most of the
      // damping an operator feels is the hand's own.
      sdk::real("damping", "N*s/m", 0.5, 0, 100, "Viscous friction of the arm."),
      // Human arm end-point stiffness is a few hundred N/m in a relaxed
      // posture (Mussa-Ivaldi, Hogan and Bizzi 1985) and grows with grip
      // force; a light pinch grip on an MTM handle sits at the low end.
      sdk::real("hand_stiffness", "N/m", 300, 0, 5000,
                "Stiffness with which the hand pulls the handle to its target."),
      // Hajian and Howe (1997) report fingertip damping of a few N*s/m;
      // with the defaults the hand-arm system is underdamped (zeta ~ 0.3)
      // at about 5.5 Hz, as a human grip on a light handle is.
      sdk::real("hand_damping", "N*s/m", 5, 0, 200, "Damping of the hand's grip."),
      // Visuo-motor reaction times are 0.15-0.25 s; a practised operator
      // following a known path anticipates, so the low end.
      sdk::real("delay", "s", 0.15, 0, 1, "Reaction delay: the hand tracks the target of delay ago."),
      // Physiological tremor is tens of micrometres RMS per axis at 8-12 Hz
      // (Riviere et al., hand motion of microsurgeons).
      sdk::real("tremor_amplitude", "m", 5e-5, 0, 0.005, "RMS tremor of the hand, per axis."),
      sdk::real("tremor_frequency", "Hz", 10, 1, 30, "Centre of the tremor band."),
      sdk::text("trajectory", "hold", "The operator's script: hold, line, circle or press."),
      sdk::vec3("centre", "m", 0, 0, 0, -10, 10, "Hold point; centre of circle and press."),
      sdk::real("radius", "m", 0.02, 0, 1, "Radius of circle and press, in the x-y plane."),
      sdk::real("period", "s", 4, 0.1, 1000,
                "One lap (circle, press), one back-and-forth (line); the press's descent."),
      sdk::real("depth", "m", 0.005, 0, 0.1, "How far below centre the press circle runs."),
      sdk::vec3("point_a", "m", -0.02, 0, 0, -10, 10, "Line: where it starts."),
      sdk::vec3("point_b", "m", 0.02, 0, 0, -10, 10, "Line: the far end."),
      sdk::integer("seed", 1, 0, 4294967295.0, "Seed of the tremor's phases."),
      // The MTM's motors saturate at a few newtons at the handle.
      sdk::real("max_force", "N", 5, 0, 20, "Limit on the commanded force's norm."),
      // A scripted press of one button or pedal, so that a script's
      // `on pedal("coag")` rule runs without a foot on a real pedal.
      sdk::integer("press_button", -1, -1, 31,
                   "Button bit the operator presses (1: the coag pedal, see VFIX_BUTTON_*; -1: none)."),
      sdk::real("press_at", "s", 1, 0, 1e6, "When the press starts, from the first sample."),
      sdk::real("press_for", "s", 0.2, 0.001, 1e6, "How long the button is held."));
  static constexpr uint32_t kMass = sdk::index_of(kParams, "mass");
  static constexpr uint32_t kDamping = sdk::index_of(kParams, "damping");
  static constexpr uint32_t kHandStiffness = sdk::index_of(kParams, "hand_stiffness");
  static constexpr uint32_t kHandDamping = sdk::index_of(kParams, "hand_damping");
  static constexpr uint32_t kDelay = sdk::index_of(kParams, "delay");
  static constexpr uint32_t kTremorAmplitude = sdk::index_of(kParams, "tremor_amplitude");
  static constexpr uint32_t kTremorFrequency = sdk::index_of(kParams, "tremor_frequency");
  static constexpr uint32_t kTrajectory = sdk::index_of(kParams, "trajectory");
  static constexpr uint32_t kCentre = sdk::index_of(kParams, "centre");
  static constexpr uint32_t kRadius = sdk::index_of(kParams, "radius");
  static constexpr uint32_t kPeriod = sdk::index_of(kParams, "period");
  static constexpr uint32_t kDepth = sdk::index_of(kParams, "depth");
  static constexpr uint32_t kPointA = sdk::index_of(kParams, "point_a");
  static constexpr uint32_t kPointB = sdk::index_of(kParams, "point_b");
  static constexpr uint32_t kSeed = sdk::index_of(kParams, "seed");
  static constexpr uint32_t kMaxForce = sdk::index_of(kParams, "max_force");
  static constexpr uint32_t kPressButton = sdk::index_of(kParams, "press_button");
  static constexpr uint32_t kPressAt = sdk::index_of(kParams, "press_at");
  static constexpr uint32_t kPressFor = sdk::index_of(kParams, "press_for");

  explicit SimMaster(const sdk::Context& ctx)
      : Device(ctx), arm_(static_cast<uint64_t>(params().number(kSeed))) {
    const double bit = params().number(kPressButton);
    press_bit_ = bit >= 0 ? static_cast<uint32_t>(bit) : 0;
    press_ = bit >= 0;
    press_from_ = params().number(kPressAt);
    press_to_ = press_from_ + params().number(kPressFor);
    const std::string& name = params().string(kTrajectory);
    if (!sim::parse_trajectory(name, trajectory_)) {
      throw sdk::Error("sim_master: trajectory '" + name + "' is not one of " +
                       sim::kTrajectoryNames);
    }
  }

  // Every lifecycle change voids the last command: a force written before
  // a deactivate must not come back on the next activate.
  void activate() override { epoch_.fetch_add(1, std::memory_order_acq_rel); }
  void deactivate() override { epoch_.fetch_add(1, std::memory_order_acq_rel); }

  vfix_rw_status read(double t, vfix_device_state& out) override {
    if (!std::isfinite(t)) return VFIX_RW_ERROR;
    const sim::MasterArmParams p = load_params();
    if (!started_) {
      // The operator's clock starts at the first sample.
      t0_ = t;
      t_last_ = t;
      arm_.start(p);
      started_ = true;
    }
    vfix_rw_status status = VFIX_RW_OK;
    if (t < t_last_) {
      status = VFIX_RW_ERROR;  // time does not run backwards; report, do not move
    } else {
      const bool armed = lifecycle() == sdk::Lifecycle::kActive &&
                         cmd_epoch_ == epoch_.load(std::memory_order_acquire);
      arm_.advance_to(t - t0_, armed ? f_cmd_T_W_ : Vec3::Zero(), p);
      t_last_ = t;
    }

    vfix_device_state s{};
    s.struct_size = sizeof(s);
    s.valid = VFIX_MEASURED_CP | VFIX_MEASURED_CV | VFIX_MEASURED_CF;
    s.t_sample = t_last_;
    vfix::store(arm_.p_WT(), s.p_WT);
    vfix::store_identity(s.R_WT);
    vfix::store(arm_.v_WT_W(), s.v_WT_W);
    vfix::store(arm_.hand_force_W(p), s.f_T_W);
    s.buttons = pressed(t_last_ - t0_) ? 1u << press_bit_ : 0u;
    s.operating_state = lifecycle() == sdk::Lifecycle::kActive ? VFIX_OPSTATE_ENABLED
                                                                : VFIX_OPSTATE_DISABLED;
    s.is_homed = 1;  // a simulated arm has no encoders to home
    s.is_busy = 0;
    if (!sdk::deliver_state(s, out)) return VFIX_RW_ERROR;
    return status;
  }

  vfix_rw_status write(double, const vfix_device_command& cmd) override {
    cmd_epoch_ = epoch_.load(std::memory_order_acquire);
    f_cmd_T_W_.setZero();  // anything refused below holds zero force
    if (!sdk::command_covers(cmd, offsetof(vfix_device_command, f_T_W) +
                                      sizeof(vfix_device_command::f_T_W))) {
      return VFIX_RW_ERROR;
    }
    switch (cmd.mode) {
      case VFIX_CMD_NONE:
        return VFIX_RW_OK;
      case VFIX_CMD_SERVO_CF: {
        // The arm has no actuated orientation in this model: tau is ignored.
        const Vec3 f = vfix::as_vec3(cmd.f_T_W);
        if (!f.allFinite()) return VFIX_RW_ERROR;
        f_cmd_T_W_ = f;
        return VFIX_RW_OK;
      }
      default:
        return VFIX_RW_ERROR;
    }
  }

  vfix_device_info info() const override {
    vfix_device_info i{};
    i.struct_size = sizeof(i);
    i.role = VFIX_ROLE_MASTER;
    i.command_modes = VFIX_CMD_SERVO_CF;
    i.max_force = params().number(kMaxForce);
    i.watchdog = 0.030;  // the dVRK's PC-FPGA watchdog
    return i;
  }

 private:
  sim::MasterArmParams load_params() const noexcept {
    const sdk::Params& q = params();
    sim::MasterArmParams p;
    p.mass = q.number(kMass);
    p.damping = q.number(kDamping);
    p.max_force = q.number(kMaxForce);
    p.hand.stiffness = q.number(kHandStiffness);
    p.hand.damping = q.number(kHandDamping);
    p.hand.delay = q.number(kDelay);
    p.hand.tremor_rms = q.number(kTremorAmplitude);
    p.hand.tremor_frequency = q.number(kTremorFrequency);
    p.hand.trajectory.kind = trajectory_;
    p.hand.trajectory.centre = q.vector(kCentre);
    p.hand.trajectory.point_a = q.vector(kPointA);
    p.hand.trajectory.point_b = q.vector(kPointB);
    p.hand.trajectory.radius = q.number(kRadius);
    p.hand.trajectory.period = q.number(kPeriod);
    p.hand.trajectory.depth = q.number(kDepth);
    return p;
  }

  bool pressed(double t_operator) const noexcept {
    return press_ && started_ && t_operator >= press_from_ && t_operator < press_to_;
  }

  sim::TrajectoryKind trajectory_ = sim::TrajectoryKind::kHold;
  bool press_ = false;
  uint32_t press_bit_ = 0;
  double press_from_ = 0, press_to_ = 0;  // s of the operator's clock
  sim::MasterArm arm_;
  std::atomic<uint32_t> epoch_{0};
  // Haptic-thread state.
  bool started_ = false;
  double t0_ = 0.0;
  double t_last_ = 0.0;
  uint32_t cmd_epoch_ = ~0u;
  Vec3 f_cmd_T_W_ = Vec3::Zero();
};

}  // namespace

VFIX_DEVICE_PLUGIN(SimMaster)
