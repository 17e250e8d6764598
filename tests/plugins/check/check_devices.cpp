// Devices with a scene check (<vfix/device_check.h>), for the DSL's tests
// of it: check_pedals refuses the coag pedal unless its pedal_source is
// "wire", the camera and bicoag pedals together (a combination no single
// rule is refused for), every scene when refuse_values is set, and gives
// a reason longer than any host's buffer when long_reason is set;
// check_accepts has the table and accepts every scene. Neither has
// hardware: they read an idle master.
#include <vfix/sdk.hpp>

#include <string>

namespace {

namespace sdk = vfix::sdk;

class IdleMaster : public sdk::Device {
 public:
  using Device::Device;
  vfix_rw_status read(double t, vfix_device_state& s) override {
    s.valid = VFIX_MEASURED_CP;
    s.t_sample = t;
    vfix::store_identity(s.R_WT);
    s.operating_state = VFIX_OPSTATE_ENABLED;
    s.is_homed = 1;
    return VFIX_RW_OK;
  }
  vfix_rw_status write(double, const vfix_device_command&) override { return VFIX_RW_OK; }
  vfix_device_info info() const override {
    return vfix_device_info{sizeof(vfix_device_info), VFIX_ROLE_MASTER, VFIX_CMD_SERVO_CF, 0, 5,
                            0.03};
  }
};

class CheckPedals final : public IdleMaster {
 public:
  static constexpr const char* kName = "check_pedals";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master whose scene check refuses some pedals.";
  static constexpr auto kParams = sdk::schema(
      sdk::text("pedal_source", "none", "\"wire\": the coag pedal can be seen."),
      sdk::boolean("refuse_values", false, "Refuse every scene.", 0),
      sdk::boolean("long_reason", false, "Refuse coag with a 4000-character reason.", 0));
  static constexpr uint32_t kSource = sdk::index_of(kParams, "pedal_source");
  static constexpr uint32_t kRefuse = sdk::index_of(kParams, "refuse_values");
  static constexpr uint32_t kLong = sdk::index_of(kParams, "long_reason");
  using IdleMaster::IdleMaster;

  static bool check_scene(const sdk::Params& p, uint32_t buttons, std::string& why) {
    if (p.flag(kRefuse)) {
      why = "check_pedals refuses every scene with refuse_values: true";
      return false;
    }
    if ((buttons & VFIX_BUTTON_COAG) != 0 && p.flag(kLong)) {
      why = "coag: " + std::string(4000, 'x') + " END";
      return false;
    }
    if ((buttons & VFIX_BUTTON_COAG) != 0 && p.string(kSource) != "wire") {
      why = "pedal(\"coag\") on check_pedals: pedal_source \"" + p.string(kSource) +
            "\" carries no coag; add pedal_source: \"wire\"";
      return false;
    }
    const uint32_t pair = VFIX_BUTTON_CAMERA | VFIX_BUTTON_BICOAG;
    if ((buttons & pair) == pair) {
      why = "check_pedals cannot see camera and bicoag in one scene";
      return false;
    }
    return true;
  }
};

class CheckAccepts final : public IdleMaster {
 public:
  static constexpr const char* kName = "check_accepts";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A master whose scene check accepts every scene.";
  static constexpr auto kParams = sdk::schema(sdk::real("max_force", "N", 5, 0, 10, "Unused."));
  using IdleMaster::IdleMaster;
  static bool check_scene(const sdk::Params&, uint32_t, std::string&) { return true; }
};

}  // namespace

VFIX_PLUGINS(CheckPedals, CheckAccepts)
