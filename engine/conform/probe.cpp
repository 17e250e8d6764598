#include "conform/probe.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <span>

#include "render/algorithm1.hpp"

namespace vfix::conform {

std::unique_ptr<Instance> default_instance(const Context& c, CheckResult* why) {
  std::string error;
  auto f = Instance::create(c.subject, c.subject.defaults(), &error);
  if (f == nullptr && why != nullptr)
    *why = CheckResult::skip("cannot be created with its defaults (see create-destroy): " + error);
  return f;
}

bool all_finite(const vfix_vf_element& e) noexcept {
  static_assert(sizeof e % sizeof(double) == 0, "vfix_vf_element holds doubles only");
  double d[sizeof e / sizeof(double)];
  std::memcpy(d, &e, sizeof e);
  for (double x : d)
    if (!std::isfinite(x)) return false;
  return true;
}

bool same_bits(const Elements& a, const Elements& b) noexcept {
  return a.n == b.n && (a.n == 0 || std::memcmp(a.data.data(), b.data.data(),
                                                sizeof(vfix_vf_element) * a.n) == 0);
}

Vec3 rendered_force(const Elements& e, const Vec3& p, const Vec3& v) noexcept {
  return render::render(std::span<const vfix_vf_element>(e.data.data(), e.n), p, v, 1e12).f_T_W;
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

std::string mm(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f) mm", p.x() * 1e3, p.y() * 1e3, p.z() * 1e3);
  return buf;
}

std::string replay(const Context& c) {
  return " (replay with --seed " + std::to_string(c.options.seed) + ")";
}

}  // namespace vfix::conform
