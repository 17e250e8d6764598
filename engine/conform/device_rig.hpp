// What the device checks share: an instance created with the defaults plus
// the run's --set assignments (a networked device needs its peer's
// address: its emulator or the hardware must be up), driven through the C
// ABI, with the commands of every mode it declares.
#pragma once

#include <vfix/abi.h>

#include <memory>
#include <string>
#include <vector>

#include "conform/check.hpp"
#include "conform/subject.hpp"

namespace vfix::conform {

class DeviceRig {
 public:
  // Null and a SKIP (cannot be created) or FAIL (the --set assignments do
  // not apply) in `why`.
  static std::unique_ptr<DeviceRig> create(const Context& c, CheckResult* why);
  // Created, configured and activated; with needs_stats, a device that
  // reports no link stats is a SKIP (what it commands cannot be seen).
  // Null and the SKIP or FAIL in `why`.
  static std::unique_ptr<DeviceRig> active(const Context& c, bool needs_stats, CheckResult* why);

  const vfix_device_api& api() const { return *inst_->device(); }
  void* self() const { return inst_->get(); }
  vfix_device_info info() const;

  // configure then activate; false with the plugin's reason in `error`.
  bool configure(std::string* error);
  bool activate(std::string* error);
  int32_t deactivate() { return api().deactivate(self()); }
  int32_t read(double t, vfix_device_state& s) const;
  int32_t write(double t, const vfix_device_command& cmd) const {
    return api().write(self(), t, &cmd);
  }
  // The device's link stats (ABI 1.4); false when it reports none.
  bool stats(vfix_device_link_stats& out) const;

  // A command of each mode the device declares (NONE first, then the
  // force modes): a force of `force` N for SERVO_CF, one impedance element
  // whose force at the device's last pose is `force` for SERVO_CI, a hold
  // at the last pose pressing `force` N along -z for ADMITTANCE (f_des),
  // a hold at the last pose for SERVO_CP. `p` is the last measured position.
  std::vector<vfix_device_command> commands(double force, const double p[3]) const;

  // Release the instance (its destructor runs: the device must be left at
  // zero force).
  void destroy() { inst_.reset(); }

 private:
  std::unique_ptr<Instance> inst_;
};

// Defaults plus Options::sets; false with the first refusal in `error`.
bool device_params(const Context& c, plugin::ParamSet& out, std::string* error);

// "CF", "CI", ... for messages.
const char* command_mode_name(uint32_t mode);

}  // namespace vfix::conform
