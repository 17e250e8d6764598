// A rigid, frictionless plane touched by a ball probe: penalty contact
// (spring and damper along the normal, pushing only, never pulling).
#pragma once

#include <vfix/frames.hpp>

namespace vfix::simdev {

struct PlaneEnvironment {
  Vec3 point_W = Vec3::Zero();   // m, on the surface
  Vec3 normal_W = Vec3::UnitZ(); // unit, out of the material; zero = no plane
  double stiffness = 0.0;        // N/m
  double damping = 0.0;          // N*s/m
};

struct ContactState {
  double penetration;  // m, > 0 when the ball is in the material
  Vec3 f_W;            // N, force of the environment on the probe
};

// Ball of `radius` centred at p_WB moving at v_WB_W.
ContactState ball_plane_contact(const PlaneEnvironment& env, double radius, const Vec3& p_WB,
                                const Vec3& v_WB_W) noexcept;

// The environment's normal as a unit vector, or zero when it has none.
Vec3 unit_or_zero(const Vec3& v) noexcept;

}  // namespace vfix::simdev
