// Frictionless penalty contact between the ball probe and the environment,
// a surface model of the scene reached through the SDK (the a-priori mesh,
// or the deformed phantom that stands for the real anatomy).
//
// The probe is a ball of radius r centred at c. Its depth in the material is
//   d = r - signed_distance(c)            (contact when d > 0)
// and the environment pushes it out along the outward direction n at c
// (SurfacePoint::outward: the distance gradient, so the force is a potential
// field even around edges and corners) with a spring and a damper:
//   f = max(0, k d - b v.n) n
// k is the touched triangle's stiffness annotation when it has one (the
// per-region tissue stiffness a palpation fixture feels), else the default
// contact stiffness. Frictionless: no force across n. The damper acts both
// ways (a dissipator, so the contact is passive) but the force is clipped at
// zero, so that a probe leaving faster than the tissue springs back is never
// pulled in (a sticky contact no real surface has).
//
// Threads: construct and bind on the [main-thread]; evaluate() on one
// simulation thread at a time (the [haptic-thread]): noexcept, no
// allocation (the query cache lives in the object), one closest-point query.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>
#include <vfix/sdk.hpp>

#include <cstdint>

namespace vfix::sim {

struct ContactParams {
  double default_stiffness = 0.0;  // N/m, for triangles without an annotation
  double damping = 0.0;            // N*s/m
  double probe_radius = 0.0;       // m
};

struct ContactState {
  bool touching = false;
  double depth = 0.0;           // m, r - signed distance, > 0 when touching
  double stiffness = 0.0;       // N/m, the k used (0 when not touching)
  Vec3 n_W = Vec3::Zero();      // unit outward direction at the probe (zero: no model)
  Vec3 f_W = Vec3::Zero();      // N, force of the environment on the probe
  uint32_t triangle = 0;        // the closest triangle, when there is a model
};

// The contact law alone, for one closest-point answer (any thread).
ContactState penalty_contact(const sdk::SurfacePoint& closest, const Vec3& c_W, const Vec3& v_W,
                             const ContactParams& p) noexcept;

class SurfaceContact {
 public:
  SurfaceContact() = default;  // free space: never any contact
  explicit SurfaceContact(const sdk::SurfaceModel& model) noexcept : model_(model) {}

  bool has_environment() const noexcept { return model_.bound(); }

  // The contact of the probe centred at c_W moving at v_W. No model, or a
  // query the model cannot answer (a non-finite c), gives no contact.
  ContactState evaluate(const Vec3& c_W, const Vec3& v_W, const ContactParams& p) noexcept;

 private:
  sdk::SurfaceModel model_;
  vfix_query_cache cache_{};
};

}  // namespace vfix::sim
