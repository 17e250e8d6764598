// The base of the deliberately faulty fixtures: the bundled wall (a plane
// the tool may not enter), conformant in every respect. Each faulty_*.cpp
// changes it in exactly one way, so that `vfix conform` fails exactly one
// check on it.
#pragma once

#include <vfix/sdk.hpp>

#include <cmath>

namespace faulty {

using vfix::Vec3;
namespace sdk = vfix::sdk;

inline constexpr double kMaxStiffness = 5000.0;  // N/m
inline constexpr double kMaxDamping = 50.0;      // N*s/m

inline constexpr auto kWallParams = sdk::schema(
    sdk::vec3("point", "m", 0, 0, 0, -10, 10, "A point on the plane, in the world frame."),
    sdk::vec3("normal", "", 0, 0, 1, -1, 1, "The side the tool belongs to; normalised."),
    sdk::real("stiffness", "N/m", 500, 0, kMaxStiffness, "Spring pushing the tool out."),
    sdk::real("damping", "N*s/m", 2, 0, kMaxDamping, "Damper along the normal while inside."));
inline constexpr uint32_t kPoint = 0, kNormal = 1, kStiffness = 2, kDamping = 3;

// The wall's element for a given normal; false when there is none.
inline bool wall_element(const sdk::Params& params, const Vec3& p_WT, const Vec3& n,
                         vfix_vf_element& el) noexcept {
  const double length = n.norm();
  if (!(length > 1e-9)) return false;
  const Vec3 n_W = n / length;
  const Vec3 p_WP = params.vector(kPoint);
  el = sdk::make_element(vfix::frame_from_z(n_W), p_WT - n_W * n_W.dot(p_WT - p_WP));
  el.k_neg[2] = params.number(kStiffness);
  el.b_neg[2] = params.number(kDamping);
  return true;
}

class Wall : public sdk::Fixture {
 public:
  static constexpr auto kParams = kWallParams;
  using Fixture::Fixture;
  uint32_t evaluate(const sdk::FixtureInput& in, sdk::Elements out) override {
    if (out.empty() || !in.p_WT.allFinite()) return 0;
    return wall_element(params(), in.p_WT, params().vector(kNormal), out[0]) ? 1 : 0;
  }
  vfix_fixture_info info() const override {
    return sdk::fixture_info(1, kMaxStiffness, kMaxDamping, 0.0);
  }
};

}  // namespace faulty
