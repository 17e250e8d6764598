// A plugin's output at a fixed input, as bytes to compare: what
// rejects-out-of-range and param-thread-safety look at, for a fixture (its
// elements) or a behaviour (its whole output: entered once at the input,
// then evaluated there; the slave 0.5 mm off the master reading 2 N). One
// per thread. Child-process code.
#pragma once

#include <memory>
#include <string>

#include "conform/behavior_rig.hpp"
#include "conform/check.hpp"
#include "conform/probe.hpp"

namespace vfix::conform {

class FixedProbe {
 public:
  FixedProbe(const Context& c, const Instance& f);
  // Evaluates at tool position `p` into `out`.
  void at(const Vec3& p, std::string& out);

 private:
  const Instance& f_;
  bool behavior_;
  Elements elements_;
  std::unique_ptr<BehaviorRig> rig_;
  bool entered_ = false;
  Vec3 entered_at_ = Vec3::Zero();
};

}  // namespace vfix::conform
