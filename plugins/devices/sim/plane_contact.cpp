#include "sim/plane_contact.hpp"

#include <cmath>

namespace vfix::simdev {

Vec3 unit_or_zero(const Vec3& v) noexcept {
  const double n = v.norm();
  return (n > 1e-9 && std::isfinite(n)) ? Vec3(v / n) : Vec3::Zero();
}

ContactState ball_plane_contact(const PlaneEnvironment& env, double radius, const Vec3& p_WB,
                                const Vec3& v_WB_W) noexcept {
  const Vec3 n = unit_or_zero(env.normal_W);
  ContactState c{0.0, Vec3::Zero()};
  if (n.isZero(0.0)) return c;
  c.penetration = radius - n.dot(p_WB - env.point_W);
  if (c.penetration <= 0.0) return c;
  // Penetration rate is -v.n. The damper may not pull the probe in while
  // it leaves fast (a sticky contact that no real surface has), so the
  // normal force is clipped at zero.
  const double f_n = env.stiffness * c.penetration - env.damping * n.dot(v_WB_W);
  if (f_n > 0.0) c.f_W = f_n * n;
  return c;
}

}  // namespace vfix::simdev
