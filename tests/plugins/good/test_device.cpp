// A well-formed device for the lifecycle tests. It logs every lifecycle step
// (so a test can check their order), reads back the force last commanded as
// its measured force, zeroes it on deactivate, and asks to be deactivated
// when commanded more than max_force. With servo_ci it declares
// VFIX_CMD_SERVO_CI too (a master that renders impedances itself, as the
// dVRK does) and takes the force the engine sends alongside the elements.
#include <vfix/sdk.hpp>

namespace {

using vfix::sdk::boolean;
using vfix::sdk::real;

class TestDevice final : public vfix::sdk::Device {
 public:
  static constexpr const char* kName = "test_device";
  static constexpr const char* kVersion = "0.4.0";
  static constexpr const char* kDescription = "A simulated master that records its commands.";
  static constexpr auto kParams = vfix::sdk::schema(
      real("max_force", "N", 10, 0, 50, "Force above which the device asks to deactivate."),
      boolean("fail_configure", false, "Refuse configure, to test the error path.", 0),
      boolean("fail_activate", false, "Refuse activate, to test the error path.", 0),
      boolean("fail_create", false, "Refuse to be created, to test the error path.", 0),
      boolean("servo_ci", false, "Declare VFIX_CMD_SERVO_CI as well as SERVO_CF.", 0));
  static constexpr uint32_t kMaxForce = vfix::sdk::index_of(kParams, "max_force");
  static constexpr uint32_t kFailConfigure = vfix::sdk::index_of(kParams, "fail_configure");
  static constexpr uint32_t kFailActivate = vfix::sdk::index_of(kParams, "fail_activate");
  static constexpr uint32_t kFailCreate = vfix::sdk::index_of(kParams, "fail_create");
  static constexpr uint32_t kServoCi = vfix::sdk::index_of(kParams, "servo_ci");

  explicit TestDevice(const vfix::sdk::Context& ctx) : Device(ctx) {
    if (params().flag(kFailCreate)) throw vfix::sdk::Error("fail_create is set");
    say("create");
  }
  ~TestDevice() override {
    char line[96];
    std::snprintf(line, sizeof line, "destroy (force %g N)", force_.norm());
    say(line);
  }
  TestDevice(const TestDevice&) = delete;
  TestDevice& operator=(const TestDevice&) = delete;

  void configure() override {
    if (params().flag(kFailConfigure)) throw vfix::sdk::Error("no peer at the simulated address");
    say("configure");
  }
  void activate() override {
    if (params().flag(kFailActivate)) throw vfix::sdk::Error("motors did not power on");
    say("activate");
  }
  void deactivate() override {
    force_.setZero();
    say("deactivate");
  }

  vfix_rw_status read(double t, vfix_device_state& s) override {
    s.valid = VFIX_MEASURED_CF;
    s.t_sample = t;
    vfix::store(force_, s.f_T_W);
    s.operating_state = lifecycle() == vfix::sdk::Lifecycle::kActive ? VFIX_OPSTATE_ENABLED
                                                                      : VFIX_OPSTATE_DISABLED;
    return VFIX_RW_OK;
  }

  vfix_rw_status write(double, const vfix_device_command& cmd) override {
    const bool ci = cmd.mode == VFIX_CMD_SERVO_CI && params().flag(kServoCi);
    if (cmd.mode != VFIX_CMD_SERVO_CF && !ci) return VFIX_RW_ERROR;
    const vfix::Vec3 f = vfix::as_vec3(cmd.f_T_W);
    if (f.norm() > params().number(kMaxForce)) {
      force_.setZero();
      return VFIX_RW_DEACTIVATE;
    }
    force_ = f;
    return VFIX_RW_OK;
  }

  vfix_device_info info() const override {
    const uint32_t modes =
        VFIX_CMD_SERVO_CF | (params().flag(kServoCi) ? VFIX_CMD_SERVO_CI : 0u);
    return vfix_device_info{sizeof(vfix_device_info), VFIX_ROLE_MASTER, modes, 0,
                            params().number(kMaxForce), 0.03};
  }

 private:
  void say(const char* what) const {
    char line[128];
    std::snprintf(line, sizeof line, "test_device: %s", what);
    vfix::sdk::log(host(), VFIX_LOG_INFO, line);
  }

  vfix::Vec3 force_ = vfix::Vec3::Zero();
};

}  // namespace

VFIX_DEVICE_PLUGIN(TestDevice)
