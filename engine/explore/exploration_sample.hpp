// The exploration data set's samples (the paper's section 3: "the shape and
// the local surface normals of the environment are estimated and saved in
// an exploration data set").
//
// TapSample is what the haptic thread hands over each tick (the slave's
// raw state), ExplorationSample what the contact estimator makes of it.
// Both are trivially copyable so that they cross threads through an
// SpscRing. Units SI, frame W.
#pragma once

#include <vfix/frames.hpp>

#include <cstdint>

namespace vfix::explore {

// [haptic] One tick of the slave, as read. Plain arrays: Eigen's vectors
// are not trivially copyable, and the ring copies slots with memcpy
// semantics.
struct TapSample {
  double t = 0;                  // s, the tick's time
  double tool_W[3] = {0, 0, 0};  // m, probe centre
  double R_WT[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major tool orientation
  double force_W[3] = {0, 0, 0};  // N, measured force of the environment on the tool
  uint32_t mode = ~0u;           // the active mode's index (~0u: none)
};

struct ExplorationSample {
  double t = 0;                   // s
  Vec3 tool_W = Vec3::Zero();     // m, probe centre as read
  double R_WT[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 force_W = Vec3::Zero();    // N, force as read (bias not removed)
  Vec3 contact_W = Vec3::Zero();  // m, estimated contact point (valid in contact)
  Vec3 normal_W = Vec3::UnitZ();  // unit, estimated outward normal (valid in contact)
  bool in_contact = false;        // the estimator's hysteresis, with a full window
  uint32_t mode = ~0u;
};

}  // namespace vfix::explore
