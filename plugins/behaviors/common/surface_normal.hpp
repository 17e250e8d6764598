// The surface normal a behaviour regulates force along, chosen per tick from
// the best source there is (see NormalChoice in contact_normal.hpp) and
// low-passed, so that a change of source (first touch: approach direction
// -> measured normal) turns the force-control direction over a few tens of
// milliseconds instead of in one tick.
//
// Thread: bind() on the main thread (may throw sdk::Error for an unknown
// model); the rest on the haptic thread, noexcept and allocation-free.
#pragma once

#include "common/contact_normal.hpp"

#include <vfix/sdk.hpp>

#include <string>

namespace vfix::behaviors {

struct SurfaceNormalParams {
  uint32_t filter_width = 30;       // samples of the force's moving average (paper: 30 at 1 kHz)
  double engage_force = 0.2;        // N, contact above
  double release_force = 0.1;       // N, no contact below
  double smoothing_time = 0.03;     // s, time constant of the direction's low-pass
  Vec3 approach_W = -Vec3::UnitZ(); // direction the probe moves to find the surface
};

class SurfaceNormal {
 public:
  // [main-thread] "" binds no model.
  void bind(const vfix_host* host, const std::string& model_name);
  void configure(const SurfaceNormalParams& p) noexcept;
  // [haptic-thread] Forget the filter's history and start from the current
  // sources (called on enter()).
  void reset() noexcept;
  // [haptic-thread] Take this tick's sensor reading and return the outward
  // normal (unit, W) at the slave's probe.
  NormalChoice update(const sdk::BehaviorInput& in) noexcept;

  bool in_contact() const noexcept { return contact_.in_contact(); }
  Vec3 mean_force() const noexcept { return contact_.mean_force(); }
  const NormalChoice& last() const noexcept { return last_; }

 private:
  NormalChoice raw(const sdk::BehaviorInput& in) noexcept;

  ContactNormal contact_;
  sdk::SurfaceModel model_;
  vfix_query_cache cache_{};
  SurfaceNormalParams params_;
  NormalChoice last_;
  bool primed_ = false;
};

}  // namespace vfix::behaviors
