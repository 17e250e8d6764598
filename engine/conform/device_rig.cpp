#include "conform/device_rig.hpp"

#include <vfix/frames.hpp>

#include <cstddef>

#include "plugin/instance.hpp"

namespace vfix::conform {

bool device_params(const Context& c, plugin::ParamSet& out, std::string* error) {
  out = c.subject.defaults();
  for (const std::string& a : c.options.sets) {
    std::string why;
    // As `vfix run --set`: a bare number for a parameter with a unit is refused.
    if (!out.parse_assignment(a, &why, plugin::BareNumber::kRefuse)) {
      if (error != nullptr) *error = "--set " + a + ": " + why;
      return false;
    }
  }
  return true;
}

std::unique_ptr<DeviceRig> DeviceRig::create(const Context& c, CheckResult* why) {
  plugin::ParamSet params = c.subject.defaults();
  std::string error;
  if (!device_params(c, params, &error)) {
    if (why != nullptr) *why = CheckResult::fail(error);
    return nullptr;
  }
  std::unique_ptr<Instance> inst = Instance::create(c.subject, params, &error);
  if (inst == nullptr || inst->device() == nullptr) {
    if (why != nullptr)
      *why = CheckResult::skip("cannot be created with its defaults (see create-destroy): " + error);
    return nullptr;
  }
  std::unique_ptr<DeviceRig> rig(new DeviceRig());
  rig->inst_ = std::move(inst);
  return rig;
}

std::unique_ptr<DeviceRig> DeviceRig::active(const Context& c, bool needs_stats,
                                             CheckResult* why) {
  std::unique_ptr<DeviceRig> d = create(c, why);
  if (d == nullptr) return nullptr;
  vfix_device_link_stats st{};
  std::string error;
  CheckResult r;
  if (needs_stats && !d->stats(st))
    r = CheckResult::skip("the device reports no link stats (get_link_stats, ABI 1.4): the "
                          "force it commands cannot be observed");
  else if (!d->configure(&error))
    r = CheckResult::fail("configure failed: " + error);
  else if (!d->activate(&error))
    r = CheckResult::fail("activate failed: " + error);
  else
    return d;
  if (why != nullptr) *why = std::move(r);
  return nullptr;
}

vfix_device_info DeviceRig::info() const {
  vfix_device_info i{};
  i.struct_size = sizeof i;
  api().get_info(self(), &i);
  return i;
}

bool DeviceRig::configure(std::string* error) {
  plugin::ErrorBuffer why;
  if (api().configure(self(), why.data(), why.size()) == 0) return true;
  if (error != nullptr) *error = why.reason();
  return false;
}

bool DeviceRig::activate(std::string* error) {
  plugin::ErrorBuffer why;
  if (api().activate(self(), why.data(), why.size()) == 0) return true;
  if (error != nullptr) *error = why.reason();
  return false;
}

int32_t DeviceRig::read(double t, vfix_device_state& s) const {
  s = vfix_device_state{};
  s.struct_size = sizeof s;
  return api().read(self(), t, &s);
}

bool DeviceRig::stats(vfix_device_link_stats& out) const {
  out = vfix_device_link_stats{};
  out.struct_size = sizeof out;
  const vfix_device_api& a = api();
  if (a.struct_size < offsetof(vfix_device_api, get_link_stats) + sizeof(a.get_link_stats) ||
      a.get_link_stats == nullptr)
    return false;
  return a.get_link_stats(self(), &out) == 0;
}

std::vector<vfix_device_command> DeviceRig::commands(double force, const double p[3]) const {
  const uint32_t modes = info().command_modes;
  auto blank = [&] {
    vfix_device_command c{};
    c.struct_size = sizeof c;
    store_identity(c.R_des_WT);
    return c;
  };
  std::vector<vfix_device_command> out;
  out.push_back(blank());  // NONE
  if ((modes & VFIX_CMD_SERVO_CF) != 0) {
    vfix_device_command c = blank();
    c.mode = VFIX_CMD_SERVO_CF;
    c.f_T_W[2] = force;
    out.push_back(c);
  }
  if ((modes & VFIX_CMD_SERVO_CI) != 0) {
    // A spring along z anchored 1 cm below the tool: `force` N upward.
    vfix_device_command c = blank();
    c.mode = VFIX_CMD_SERVO_CI;
    c.f_T_W[2] = force;
    c.ci_count = 1;
    c.ci_flags = VFIX_CI_EXACT;
    vfix_vf_element& e = c.ci[0];
    store_identity(e.R_WC);
    e.p_WC[0] = p[0];
    e.p_WC[1] = p[1];
    e.p_WC[2] = p[2] + 0.01;
    e.k_neg[2] = force / 0.01;
    out.push_back(c);
  }
  if ((modes & VFIX_CMD_ADMITTANCE) != 0) {
    // Hold the position, press `force` N along -z (a slave's contact force).
    vfix_device_command c = blank();
    c.mode = VFIX_CMD_ADMITTANCE;
    for (int i = 0; i < 3; ++i) c.p_des_WT[i] = p[i];
    c.f_des = force;
    c.n_d_W[2] = -1;
    out.push_back(c);
  }
  if ((modes & VFIX_CMD_SERVO_CP) != 0) {
    vfix_device_command c = blank();
    c.mode = VFIX_CMD_SERVO_CP;
    for (int i = 0; i < 3; ++i) c.p_des_WT[i] = p[i];
    out.push_back(c);
  }
  return out;
}

const char* command_mode_name(uint32_t mode) {
  switch (mode) {
    case VFIX_CMD_NONE: return "NONE";
    case VFIX_CMD_SERVO_CF: return "SERVO_CF";
    case VFIX_CMD_SERVO_CP: return "SERVO_CP";
    case VFIX_CMD_SERVO_CI: return "SERVO_CI";
    case VFIX_CMD_ADMITTANCE: return "ADMITTANCE";
    default: return "unknown";
  }
}

}  // namespace vfix::conform
