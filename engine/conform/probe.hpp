// What the fixture checks share: an instance with the defaults, element
// tests, the rendered force, number formatting. Child-process code.
#pragma once

#include <vfix/abi.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "conform/check.hpp"

namespace vfix::conform {

// An instance with the reference defaults, or null with `why` set to a SKIP
// naming the reason (create-destroy is the check that fails for it).
std::unique_ptr<Instance> default_instance(const Context& c, CheckResult* why);

// A buffer of element_capacity(info) elements.
struct Elements {
  explicit Elements(uint32_t capacity) : data(capacity) {}
  std::vector<vfix_vf_element> data;
  uint32_t n = 0;
  uint32_t capacity() const { return static_cast<uint32_t>(data.size()); }
  uint32_t evaluate(const Instance& f, const vfix_fixture_input& in) noexcept {
    n = f.evaluate(in, data.data(), capacity());
    return n;
  }
};

bool all_finite(const vfix_vf_element& e) noexcept;
// Same count and the same bits in every element.
bool same_bits(const Elements& a, const Elements& b) noexcept;
// Algorithm 1's force with a limit too large to saturate.
Vec3 rendered_force(const Elements& e, const Vec3& p, const Vec3& v) noexcept;

// "%.3g", and "(x, y, z) mm" for a position in metres.
std::string num(double x);
std::string mm(const Vec3& p);
// " (replay with --seed S)"
std::string replay(const Context& c);

}  // namespace vfix::conform
