// The paper's Algorithm 1 (Master Virtual Fixtures Controller): virtual-fixture
// elements -> one force on the master's tool.
//
// Thread: haptic. Everything here is noexcept, allocation-free and bounded in
// time (one pass over the elements), so the loop may call it every tick.
#pragma once

#include <vfix/abi.h>

#include <Eigen/Core>

#include <cstdint>
#include <span>

namespace vfix::render {

// The force one element exerts on the tool, f_T_W, spatial (W).
// Sign convention, deadbands and the e_i <= 0 tie-break are those of the
// vfix_vf_element comment in <vfix/abi.h>. A non-finite input or result
// gives zero: a corrupt element must not push the operator's hand.
Eigen::Vector3d element_force(const vfix_vf_element& element, const Eigen::Vector3d& p_WT,
                              const Eigen::Vector3d& v_WT_W) noexcept;

struct RenderResult {
  Eigen::Vector3d f_T_W;    // N, spatial; |f_T_W| <= max_force
  double unsaturated_norm;  // N, |sum of elements| before saturation
  bool saturated;           // the sum was scaled down to max_force
  uint32_t rejected;        // elements dropped for a non-finite input or result
};

// Sum of the elements (the paper's "simple combinations"), then saturated by
// scaling the magnitude to max_force with the direction kept: clipping per
// axis would turn a fixture's push into a different direction. A
// non-positive or non-finite max_force allows no force at all, so a device
// that declares no limit gets none rather than an unbounded one. A
// non-finite tool state gives zero force.
RenderResult render(std::span<const vfix_vf_element> elements, const Eigen::Vector3d& p_WT,
                    const Eigen::Vector3d& v_WT_W, double max_force) noexcept;

}  // namespace vfix::render
