#include "sim/surface_contact.hpp"

#include <cmath>

namespace vfix::sim {

ContactState penalty_contact(const sdk::SurfacePoint& closest, const Vec3& c_W, const Vec3& v_W,
                             const ContactParams& p) noexcept {
  ContactState s;
  s.triangle = closest.triangle;
  s.n_W = closest.outward(c_W);
  s.depth = p.probe_radius - closest.signed_distance;
  if (!(s.depth > 0.0) || !s.n_W.allFinite()) return s;
  s.touching = true;
  // NaN is "no annotation"; a negative or infinite one never reaches here
  // (the mesh loader refuses it), but the default is the safe reading.
  const double k = closest.stiffness;
  s.stiffness = (std::isfinite(k) && k >= 0.0) ? k : p.default_stiffness;
  const double f_n = s.stiffness * s.depth - p.damping * s.n_W.dot(v_W);
  if (f_n > 0.0 && std::isfinite(f_n)) s.f_W = f_n * s.n_W;
  return s;
}

ContactState SurfaceContact::evaluate(const Vec3& c_W, const Vec3& v_W,
                                      const ContactParams& p) noexcept {
  if (!model_.bound() || !v_W.allFinite()) return ContactState{};
  sdk::SurfacePoint sp;
  if (!model_.closest(c_W, cache_, sp)) return ContactState{};
  return penalty_contact(sp, c_W, v_W, p);
}

}  // namespace vfix::sim
