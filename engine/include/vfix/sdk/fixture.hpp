// <vfix/sdk/fixture.hpp>: sdk::Fixture, a virtual fixture (the paper's
// Algorithm 1 elements at the master's tool).
// Part of the vfix C++ plugin SDK: a plugin includes <vfix/sdk.hpp>, which
// includes every part.
#pragma once

#include <vfix/abi.h>
#include <vfix/frames.hpp>
#include <vfix/sdk/plugin_base.hpp>

#include <cstdint>
#include <span>

namespace vfix::sdk {

// ---------------------------------------------------------------------------
// Fixtures
// ---------------------------------------------------------------------------

struct FixtureInput {
  double t;
  Vec3 p_WT;
  Mat3 R_WT;
  Vec3 v_WT_W;
  Vec3 w_WT_W;
};

using Elements = std::span<vfix_vf_element>;

// Fill an element: frame C and zero gains. Set gains on the result.
inline vfix_vf_element make_element(const Mat3& R_WC, const Vec3& p_WC) noexcept {
  vfix_vf_element e{};
  store(R_WC, e.R_WC);
  store(p_WC, e.p_WC);
  return e;
}

// What info() returns: the bounds the renderer and the conformance suite
// hold the fixture to (see vfix_fixture_info in <vfix/abi.h>).
constexpr vfix_fixture_info fixture_info(uint32_t max_elements, double max_stiffness,
                                         double max_damping, double max_force,
                                         uint32_t flags = 0) noexcept {
  vfix_fixture_info i{};
  i.struct_size = sizeof(vfix_fixture_info);
  i.max_elements = max_elements;
  i.max_stiffness = max_stiffness;
  i.max_damping = max_damping;
  i.max_force = max_force;
  i.flags = flags;
  return i;
}

class Fixture : public PluginBase {
 public:
  using PluginBase::PluginBase;
  // [haptic-thread] Write elements into `out`; return how many. Must not
  // allocate, lock or block. An exception is caught and counted as a fault.
  virtual uint32_t evaluate(const FixtureInput& in, Elements out) = 0;
  // [thread-safe]
  virtual vfix_fixture_info info() const = 0;
};

}  // namespace vfix::sdk
