// The error state's main-thread half: a device whose gate the haptic
// thread closed (DeviceInstance::fault) is reported once, then recovered
// without restarting vfix: DeviceInstance::recover (on_error, configure,
// activate) with a backoff between attempts (0.1 s doubling to 2 s, and on
// for as long as the run lasts: a dVRK console whose arm faulted is re-homed
// by hand, and vfix picks the arm up again). The haptic thread meanwhile
// sends zero force and holds the slave, and ramps the force back in once
// every device is back (TeleopScene). Nothing here runs on the haptic
// thread; what it shares with it is the devices' atomics.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace vfix {

namespace plugin {
class DeviceInstance;
}

struct RecoveryPolicy {
  bool enabled = true;         // false: a faulted device stays faulted (zero force) to the end
  double first_delay_s = 0.1;  // s, from the fault to the first attempt
  double max_delay_s = 2.0;    // s, the backoff's cap
  uint32_t max_attempts = 0;   // per fault; 0: no limit
};

struct RecoveryEvent {
  double t = 0;              // s, on the clock poll() is given
  std::string role;          // "master", "slave"
  std::string device;        // the plugin
  enum class Kind { kFault, kAttemptFailed, kRecovered, kGaveUp } kind = Kind::kFault;
  std::string detail;        // the fault's cause, the attempt's reason
  uint32_t attempt = 0;
};

class DeviceRecovery {
 public:
  using Log = std::function<void(const std::string& line)>;
  // [main] `devices` (role, instance) must outlive this. `log` gets one line
  // per event (the fault, a failed attempt now and then, the recovery).
  DeviceRecovery(std::vector<std::pair<std::string, plugin::DeviceInstance*>> devices,
                 RecoveryPolicy policy, Log log);

  // [main] One look at every device at time `now` (s, any monotonic clock):
  // a new fault is reported, a due attempt made.
  void poll(double now);

  const std::vector<RecoveryEvent>& events() const noexcept { return events_; }
  uint64_t faults() const noexcept { return faults_; }
  uint64_t recovered() const noexcept { return recovered_; }
  // Any device faulted and not (yet) back.
  bool pending() const noexcept;

 private:
  struct Watch {
    std::string role;
    plugin::DeviceInstance* device;
    bool faulted = false;    // seen faulted, not yet recovered
    double since = 0;        // when seen faulted
    double next_attempt = 0;
    double delay = 0;
    uint32_t attempts = 0;
    bool gave_up = false;
  };
  void note(RecoveryEvent e);

  std::vector<Watch> watches_;
  RecoveryPolicy policy_;
  Log log_;
  std::vector<RecoveryEvent> events_;
  uint64_t faults_ = 0, recovered_ = 0;
};

}  // namespace vfix
