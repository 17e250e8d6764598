// A plugin's output at a fixed input, as bytes to compare: what
// rejects-out-of-range and param-thread-safety look at, for a fixture (its
// elements) or a behaviour (its whole output on the first tick after
// entering at the input: enter, then one evaluate, every time, since a
// behaviour may integrate state from tick to tick, a phase or a scan's
// progress; the slave 0.5 mm below the master reading 2 N). One per
// thread. Child-process code.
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
};

}  // namespace vfix::conform
