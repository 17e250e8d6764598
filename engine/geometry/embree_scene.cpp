#include "geometry/embree_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vfix::geometry {

namespace {

constexpr double kPad = 1.0 / (1 << 18);
constexpr auto kFloatMax = static_cast<double>(std::numeric_limits<float>::max());

std::string embree_error_text(RTCDevice d, const char* what) {
  const RTCError e = rtcGetDeviceError(d);
  return std::string("Embree: ") + what + " failed (error " + std::to_string(static_cast<int>(e)) + ")";
}

RTCBuildQuality to_rtc(EmbreeQuality q) {
  switch (q) {
    case EmbreeQuality::kLow: return RTC_BUILD_QUALITY_LOW;
    case EmbreeQuality::kHigh: return RTC_BUILD_QUALITY_HIGH;
    default: return RTC_BUILD_QUALITY_MEDIUM;
  }
}

// What the point-query callback sees: the exact query and the best so far.
struct QueryContext {
  const ClosestMesh* mesh;
  const EmbreeScene* scene;
  Vec3 p;
  uint32_t best_t;
  PointTriangleResult best;
  uint32_t tested;
};

bool on_candidate(RTCPointQueryFunctionArguments* args) {
  auto* c = static_cast<QueryContext*>(args->userPtr);
  ++c->tested;
  const PointTriangleResult r = c->mesh->test(args->primID, c->p);
  if (!(r.dist2 < c->best.dist2)) return false;
  c->best = r;
  c->best_t = args->primID;
  const float rad = c->scene->padded_radius(std::sqrt(r.dist2), c->p);
  // The radius may only shrink (Embree's contract); padding is monotone, so
  // it does, but a rounding tie must not grow it.
  if (rad < args->query->radius) {
    args->query->radius = rad;
    return true;
  }
  return false;
}

}  // namespace

const char* to_string(EmbreeQuality q) noexcept {
  switch (q) {
    case EmbreeQuality::kLow: return "low";
    case EmbreeQuality::kHigh: return "high";
    default: return "medium";
  }
}

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

EmbreeScene::EmbreeScene(std::shared_ptr<const ClosestMesh> mesh, EmbreeQuality quality)
    : mesh_(std::move(mesh)), quality_(quality), impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw std::runtime_error(embree_error_text(nullptr, "rtcNewDevice"));
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(impl_->scene, to_rtc(quality));
  if (!mesh_->empty()) {
    RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(g, to_rtc(quality));
    const auto& x = mesh_->vertices();
    const auto& t = mesh_->triangles();
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 3 * sizeof(float), x.size()));
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0,
                                                              RTC_FORMAT_UINT3, 3 * sizeof(unsigned), t.size()));
    if (!vb || !ib) {
      rtcReleaseGeometry(g);
      throw std::runtime_error(embree_error_text(impl_->device, "geometry buffer allocation"));
    }
    for (size_t i = 0; i < x.size(); ++i) {
      for (int k = 0; k < 3; ++k) vb[3 * i + k] = static_cast<float>(x[i][k]);
    }
    for (size_t i = 0; i < t.size(); ++i) {
      for (int k = 0; k < 3; ++k) ib[3 * i + k] = t[i][k];
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(impl_->scene, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE) {
    throw std::runtime_error(embree_error_text(impl_->device, "scene build"));
  }
}

EmbreeScene::~EmbreeScene() = default;

float EmbreeScene::padded_radius(double r, const Vec3& p) const noexcept {
  if (!(r < kFloatMax)) return std::numeric_limits<float>::infinity();
  const double pad = kPad * (mesh_->max_abs_coordinate() + p.cwiseAbs().maxCoeff()) + 1e-15;
  const double padded = (r + pad) * (1 + kPad);
  if (!(padded < kFloatMax)) return std::numeric_limits<float>::infinity();
  const auto f = static_cast<float>(padded);
  return static_cast<double>(f) >= padded ? f : std::nextafter(f, std::numeric_limits<float>::infinity());
}

uint32_t EmbreeScene::nearest(const Vec3& p, double radius, uint32_t& best_t,
                              PointTriangleResult& best) const noexcept {
  if (mesh_->empty()) return 0;
  QueryContext c{mesh_.get(), this, p, best_t, best, 0};
  RTCPointQuery q;
  // Beyond float range the clamped origin is not the query: search all
  // (radius infinite) rather than trust it.
  constexpr double kFloatSafe = 1e30;
  const double far = p.cwiseAbs().maxCoeff();
  q.x = static_cast<float>(std::clamp(p.x(), -kFloatSafe, kFloatSafe));
  q.y = static_cast<float>(std::clamp(p.y(), -kFloatSafe, kFloatSafe));
  q.z = static_cast<float>(std::clamp(p.z(), -kFloatSafe, kFloatSafe));
  q.time = 0;
  q.radius = far > kFloatSafe ? std::numeric_limits<float>::infinity()
                              : padded_radius(std::min(radius, std::sqrt(best.dist2)), p);
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(impl_->scene, &q, &ctx, on_candidate, &c);
  best_t = c.best_t;
  best = c.best;
  return c.tested;
}

}  // namespace vfix::geometry
