// How a mode switch blends the old behaviour's output into the new one's
// (the rule: "forces are ramped over a set time, never stepped").
//
// Master: both behaviours are rendered and the forces mixed,
//   f = (1 - w) f_old + w f_new,  w = ramp_weight(elapsed / ramp_time),
// a C1 smoothstep, so neither the force nor its rate jumps.
// Slave: commands of different modes cannot be mixed field by field, so the
// new behaviour's mode is used from the first tick, and what it would step is
// ramped instead: the motion target from where the old one aimed (or, when
// the old one held, from where the slave was) and, for an admittance command,
// the force setpoint from the old setpoint (or from the force the probe was
// applying along the new n_d). The slave's own controller bounds velocity and
// force on top.
//
// Thread: any; noexcept, allocation-free (the haptic thread calls it).
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>

namespace vfix::scene {

// 0 at s <= 0, 1 at s >= 1, 3 s^2 - 2 s^3 between; 1 for non-finite s.
double ramp_weight(double s) noexcept;

// What the slave was doing when the switch happened.
struct SlaveAtSwitch {
  Vec3 p_WT = Vec3::Zero();        // m, measured position
  Vec3 f_applied_W = Vec3::Zero(); // N, force the probe applied (-measured_cf)
};

// The slave command at weight w in [0, 1] of a ramp from `from` to `to`.
// w = 1 gives `to` exactly.
void blend_slave_command(const vfix_device_command& from, const vfix_device_command& to,
                         const SlaveAtSwitch& at_switch, double w,
                         vfix_device_command& out) noexcept;

// Every number the command's mode uses is finite (and n_d is not).
bool slave_command_finite(const vfix_device_command& cmd) noexcept;

}  // namespace vfix::scene
