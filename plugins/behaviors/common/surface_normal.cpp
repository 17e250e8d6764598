#include "common/surface_normal.hpp"

#include <algorithm>
#include <cmath>

namespace vfix::behaviors {

void SurfaceNormal::bind(const vfix_host* host, const std::string& model_name) {
  model_ = model_name.empty() ? sdk::SurfaceModel() : sdk::SurfaceModel(host, model_name);
}

void SurfaceNormal::configure(const SurfaceNormalParams& p) noexcept {
  params_ = p;
  const double a = params_.approach_W.norm();
  params_.approach_W = a > 0 && std::isfinite(a) ? Vec3(params_.approach_W / a) : Vec3(-Vec3::UnitZ());
  contact_.configure(p.filter_width, p.engage_force, p.release_force);
  primed_ = false;
}

void SurfaceNormal::reset() noexcept {
  contact_.reset();
  cache_ = vfix_query_cache{};
  primed_ = false;
}

NormalChoice SurfaceNormal::raw(const sdk::BehaviorInput& in) noexcept {
  NormalChoice c;
  if (contact_.in_contact()) {
    c.n_W = contact_.normal();
    c.source = NormalChoice::kContact;
    return c;
  }
  sdk::SurfacePoint sp;
  if (in.has_slave() && model_.bound() && model_.closest(in.p_slave_W(), cache_, sp)) {
    c.n_W = sp.outward(in.p_slave_W());
    c.source = NormalChoice::kModel;
    return c;
  }
  c.n_W = -params_.approach_W;
  c.source = NormalChoice::kApproach;
  return c;
}

NormalChoice SurfaceNormal::update(const sdk::BehaviorInput& in) noexcept {
  if (in.has_slave() && !in.slave_silent()) contact_.add(in.f_slave_W());
  const NormalChoice target = raw(in);
  if (!primed_) {
    last_ = target;
    primed_ = true;
    return last_;
  }
  // First-order low-pass of the direction, renormalised; a turn of almost
  // 180 degrees (a sign flip) is taken at once rather than through zero.
  const double dt = std::isfinite(in.dt) && in.dt > 0 ? in.dt : 0.001;
  const double a = params_.smoothing_time > 0 ? std::min(1.0, dt / params_.smoothing_time) : 1.0;
  Vec3 n = (1.0 - a) * last_.n_W + a * target.n_W;
  const double len = n.norm();
  n = len > 1e-6 ? Vec3(n / len) : target.n_W;
  last_.n_W = n;
  last_.source = target.source;
  return last_;
}

}  // namespace vfix::behaviors
