// The base of the deliberately faulty behaviours: position following,
// conformant in every respect. The slave is commanded SERVO_CP to the
// master's position plus an offset (or, with `press` > 0, ADMITTANCE:
// the same motion across -z and a downward force ramped in over 0.2 s
// after enter); the master keeps the preloaded fixtures, gets a coupling
// spring towards the slave and feels the slave's reading reflected (scaled
// by `reflect`, saturated at max_master_force). A silent device holds the
// slave and drops the extra force; without a slave only the fixtures stay.
// Each faulty_behavior_*.cpp changes it in exactly one way, so that `vfix
// conform` fails exactly one check on it.
#pragma once

#include <vfix/sdk.hpp>

#include <algorithm>
#include <cmath>

namespace faulty {

using vfix::Vec3;
namespace sdk = vfix::sdk;

inline constexpr double kMaxMasterForce = 3.0;   // N
inline constexpr double kMaxSlaveForce = 2.0;    // N
inline constexpr double kMaxCoupling = 500.0;    // N/m
inline constexpr double kMaxCouplingDamping = 5.0;  // N*s/m
inline constexpr double kRampSeconds = 0.2;

inline constexpr auto kFollowParams = sdk::schema(
    sdk::vec3("offset", "m", 0, 0, 0, -0.05, 0.05, "Slave target minus master position."),
    sdk::real("reflect", "", 0.5, 0, 1, "Share of the slave's reading fed back to the master."),
    sdk::real("coupling", "N/m", 200, 0, kMaxCoupling, "Spring pulling the master to the slave."),
    sdk::real("press", "N", 0, 0, kMaxSlaveForce, "Downward force on the slave; 0: motion only."));
inline constexpr uint32_t kOffset = 0, kReflect = 1, kCoupling = 2, kPress = 3;

class Follow : public sdk::Behavior {
 public:
  static constexpr auto kParams = kFollowParams;
  using Behavior::Behavior;

  void evaluate(const sdk::BehaviorInput& in, sdk::BehaviorOutput& out) override {
    if (!in.has_slave() || in.master_silent() || in.slave_silent()) return;  // the host's preset: hold
    // Read once per tick: two reads may straddle a set_param from the main
    // thread and mix two values in one output (each read is tear-free).
    const Vec3 offset = params().vector(kOffset);
    const Vec3 target = in.p_master_W() + offset;
    const double press = params().number(kPress);
    if (press > 0) {
      const double ramp = std::clamp(in.t_mode() / kRampSeconds, 0.0, 1.0);
      out.slave_admittance(target, in.v_master_W(), Vec3(0, 0, -1), press * ramp);
    } else {
      out.slave_servo_cp(target, in.v_master_W());
    }
    Vec3 f = -params().number(kReflect) * in.f_slave_W();
    if (f.norm() > kMaxMasterForce) f *= kMaxMasterForce / f.norm();
    out.set_master_force(f);
    vfix_vf_element e = sdk::make_element(vfix::Mat3::Identity(), in.p_slave_W() - offset);
    const double coupling = params().number(kCoupling);
    for (int i = 0; i < 3; ++i) {
      e.k_pos[i] = e.k_neg[i] = coupling;
      e.b_pos[i] = e.b_neg[i] = 1.0;
    }
    out.add_master_element(e);
  }
  vfix_behavior_info info() const override {
    return sdk::behavior_info(kMaxMasterForce, kMaxSlaveForce, 1, kMaxCoupling, kMaxCouplingDamping);
  }
};

}  // namespace faulty
