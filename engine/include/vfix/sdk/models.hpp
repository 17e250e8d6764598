// <vfix/sdk/models.hpp>: the scene's surfaces and curves as a fixture or a
// behaviour binds them (main thread) and queries them (haptic thread).
// Part of the vfix C++ plugin SDK: a plugin includes <vfix/sdk.hpp>, which
// includes every part.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>
#include <vfix/sdk/params.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace vfix::sdk {

// ---------------------------------------------------------------------------
// Models: the scene's surfaces and curves, queried at each tick
// ---------------------------------------------------------------------------

// [thread-safe] The tool is somewhere a fixture should act: finite and
// within a kilometre of the origin (no workspace is larger; beyond it
// squared distances lose all precision). A fixture returns 0 elements
// otherwise.
inline bool in_workspace(const Vec3& p_W) noexcept {
  return p_W.allFinite() && p_W.cwiseAbs().maxCoeff() <= 1e3;
}

struct SurfacePoint {
  Vec3 p_W = Vec3::Zero();   // m, closest point on the surface
  Vec3 n_W = Vec3::Zero();   // unit outward pseudonormal there
  double signed_distance = 0;  // m, + outside
  double stiffness = 0;      // N/m, the triangle's annotation; NaN when none
  uint32_t triangle = 0;
  vfix_feature feature = VFIX_FEATURE_NONE;

  // Within this distance of the surface the pseudonormal dominates
  // outward(); beyond it the direction from the closest point does.
  static constexpr double kBlend = 1e-5;  // m

  // [thread-safe] The outward unit direction at the tool p_W (whose closest
  // point this is): normalize(sign * (p_W - p_W_closest) + kBlend * n_W).
  // Away from the surface it is the gradient of the distance, so a bias or
  // a spring along it is a potential field even around edges and corners,
  // where the pseudonormal is constant over a wedge and would turn the
  // force at once; at the surface it is the pseudonormal. Continuous through
  // the surface: sign * (p - p_c) goes to zero from both sides and never
  // cancels kBlend * n, because the sign is that of n . (p - p_c).
  Vec3 outward(const Vec3& p_tool_W) const noexcept {
    const double sign = signed_distance < 0.0 ? -1.0 : 1.0;
    const Vec3 z = sign * (p_tool_W - p_W) + kBlend * n_W;
    const double n = z.norm();
    if (!(n > 0.0) || !std::isfinite(n)) return n_W;
    return z / n;
  }
};

struct CurvePoint {
  Vec3 p_W = Vec3::Zero();        // m, closest point on the curve
  Vec3 tangent_W = Vec3::Zero();  // unit, towards increasing s
  Vec3 n_W = Vec3::Zero();        // unit surface normal there, or zero
  double s = 0;                   // m, arc length
  double length = 0;              // m
  double distance = 0;            // m
};

namespace detail {
inline const vfix_model* find_model(const vfix_host* host, const std::string& name,
                                    vfix_model_kind kind) {
  if (host == nullptr || host->struct_size < offsetof(vfix_host, model_api) + sizeof(void*) ||
      host->find_model == nullptr || host->model_api == nullptr)
    throw Error("this engine offers no models (it predates ABI 1.1)");
  const vfix_model* m = host->find_model(host, name.c_str());
  const char* what = kind == VFIX_MODEL_SURFACE ? "surface" : "curve";
  if (m == nullptr) throw Error("no " + std::string(what) + " model named '" + name + "' in the scene");
  if (host->model_api->kind(m) != static_cast<uint32_t>(kind))
    throw Error("model '" + name + "' is not a " + what);
  return m;
}
}  // namespace detail

// A surface model. Bind on the main thread (constructor), query on the
// haptic thread with a cache the fixture owns.
class SurfaceModel {
 public:
  SurfaceModel() = default;  // unbound: every query fails
  // [main-thread] Throws sdk::Error naming the model when the scene has no
  // surface of that name.
  SurfaceModel(const vfix_host* host, const std::string& name)
      : model_(detail::find_model(host, name, VFIX_MODEL_SURFACE)), api_(host->model_api) {}

  bool bound() const noexcept { return model_ != nullptr; }
  // [haptic-thread] False for a non-finite query (out untouched). One cache
  // per thread that queries.
  bool closest(const Vec3& p_W, vfix_query_cache& cache, SurfacePoint& out) const noexcept {
    if (model_ == nullptr) return false;
    vfix_surface_point sp{};
    sp.struct_size = sizeof sp;
    const double q[3] = {p_W.x(), p_W.y(), p_W.z()};
    if (api_->closest_surface(model_, q, &cache, &sp) != 0) return false;
    // The engine answers finite queries with finite points; a NaN here would
    // be a bug, and must not reach a hand.
    if (!as_vec3(sp.p_W).allFinite() || !as_vec3(sp.n_W).allFinite() ||
        !std::isfinite(sp.signed_distance))
      return false;
    out.p_W = as_vec3(sp.p_W);
    out.n_W = as_vec3(sp.n_W);
    out.signed_distance = sp.signed_distance;
    out.stiffness = sp.stiffness;
    out.triangle = sp.triangle;
    out.feature = static_cast<vfix_feature>(sp.feature);
    return true;
  }
  // [thread-safe] Replacements of the geometry so far.
  uint64_t generation() const noexcept { return model_ != nullptr ? api_->generation(model_) : 0; }

 private:
  const vfix_model* model_ = nullptr;
  const vfix_model_api* api_ = nullptr;
};

class CurveModel {
 public:
  CurveModel() = default;
  // [main-thread] Throws sdk::Error naming the curve when the scene has none.
  CurveModel(const vfix_host* host, const std::string& name)
      : model_(detail::find_model(host, name, VFIX_MODEL_CURVE)), api_(host->model_api) {}

  bool bound() const noexcept { return model_ != nullptr; }
  // [haptic-thread] One cache per thread that queries.
  bool closest(const Vec3& p_W, vfix_query_cache& cache, CurvePoint& out) const noexcept {
    if (model_ == nullptr) return false;
    vfix_curve_point cp{};
    cp.struct_size = sizeof cp;
    const double q[3] = {p_W.x(), p_W.y(), p_W.z()};
    if (api_->closest_curve(model_, q, &cache, &cp) != 0) return false;
    copy(cp, out);
    return true;
  }
  // [haptic-thread] The point at arc length s (clamped to the curve); false
  // for an engine before ABI 1.3 (no curve_at) or an empty curve.
  bool at(double s, CurvePoint& out) const noexcept {
    if (model_ == nullptr || api_->struct_size < offsetof(vfix_model_api, curve_at) + sizeof(void*) ||
        api_->curve_at == nullptr)
      return false;
    vfix_curve_point cp{};
    cp.struct_size = sizeof cp;
    if (api_->curve_at(model_, s, &cp) != 0) return false;
    copy(cp, out);
    return true;
  }
  uint64_t generation() const noexcept { return model_ != nullptr ? api_->generation(model_) : 0; }

 private:
  static void copy(const vfix_curve_point& cp, CurvePoint& out) noexcept {
    out.p_W = as_vec3(cp.p_W);
    out.tangent_W = as_vec3(cp.tangent_W);
    out.n_W = as_vec3(cp.n_W);
    out.s = cp.s;
    out.length = cp.length;
    out.distance = cp.distance;
  }

  const vfix_model* model_ = nullptr;
  const vfix_model_api* api_ = nullptr;
};

}  // namespace vfix::sdk
