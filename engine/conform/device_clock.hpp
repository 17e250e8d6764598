// The device checks' clock: real seconds since the check began, as the
// engine's loop gives a device (a networked device's samples and watchdog
// run on real time, so simulated time would not do), and a tick of it.
#pragma once

#include <chrono>
#include <thread>

namespace vfix::conform {

class DeviceClock {
 public:
  double now() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  // Sleep to the next 1 ms tick: what the loop would do between two ticks.
  void tick() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace vfix::conform
