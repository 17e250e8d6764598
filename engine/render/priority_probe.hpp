// The check-time probe of a composition's priorities (issue 21): a priority
// renders the first child that returns any element, so a child that returns
// one everywhere (a fixture that returns an inert element outside its region
// instead of none) starves every child after it, and the only symptom is a
// weaker force. `vfix check` can see that before a run: it evaluates each
// priority's children (all but the last) at sample points, a grid over the
// models' bounds and points far outside them, and reports a child that
// returned elements at every one.
//
// Threads: [main-thread], before the scene's loop runs (the evaluation
// moves the fixtures' query caches and a gate's engaged state, as a tick
// would; it allocates its buffer). Never on a running composition.
#pragma once

#include <vfix/frames.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "render/composition.hpp"

namespace vfix::render {

struct PriorityProbeOptions {
  // Grid points per axis over the bounds (>= 2; the corners included).
  uint32_t grid = 5;
  // Far points: the bounds' centre plus/minus this along each axis and each
  // diagonal, m, added to half the bounds' diagonal.
  double far_m = 1.0;
  // Elements one child may return at a point (the buffer).
  uint32_t max_elements = 64;
};

struct PriorityProbeFinding {
  Composition::NodeId priority = 0;
  uint32_t child = 0;               // its index among the priority's children
  std::string priority_text;        // Composition::describe: "priority(a, b)"
  std::string child_text;           // "a"
  std::vector<std::string> starved; // the children after it
  uint32_t points = 0;              // sample points probed (it returned elements at each)
  uint32_t inert_points = 0;        // of those, where every element was inert
  std::string message;              // one line for the user, without "warning: "
};

// The children (but the last) of each priority of `c` that returned
// elements at every probed point, in priority order. `lo`, `hi`: the models'
// axis-aligned bounds in W, m (lo > hi on any axis, e.g. no models: a box of
// 0.1 m around the origin is probed instead).
std::vector<PriorityProbeFinding> probe_priorities(Composition& c, const Vec3& lo, const Vec3& hi,
                                                   const PriorityProbeOptions& options = {});

}  // namespace vfix::render
