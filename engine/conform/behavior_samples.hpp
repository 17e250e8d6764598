// The inputs the behaviour checks drive a behaviour with, all from the
// seed: random ticks (master and slave states in the reference workspace,
// slave force readings of 0..5 N in random directions, silent flags) and
// smooth trajectories (the master and the slave moving at most 1 mm a tick,
// the slave force changing smoothly). Child-process code.
#pragma once

#include <vector>

#include "conform/behavior_rig.hpp"
#include "conform/reference.hpp"

namespace vfix::conform {

class Rng;

inline constexpr double kMaxSlaveReading = 5.0;  // N

// `n` independent ticks 1 ms apart from `t0`. The master at a workspace
// sample with a velocity up to 0.1 m/s, the slave within 2 mm of it, a
// slave reading of 0..5 N in a random direction, 0..2 preloaded elements,
// and, when `silent`, one tick in ten with the master silent and one in ten
// with the slave silent. Never VFIX_BEHAVIOR_NO_SLAVE (no-slave's business).
std::vector<BehaviorSample> random_ticks(const Workspace& w, Rng& rng, std::size_t n, double t0,
                                         bool silent);

// A smooth run, one tick a sample, 1 ms apart.
struct Trajectory {
  std::string name;
  std::vector<BehaviorSample> ticks;
};

// The workspace's closed paths (10 mm/s) and `walks` smooth random walks
// (speeds up to 0.1 m/s, `walk_ticks` ticks each) for the master; the slave
// follows it 20 ticks behind and 0.5 mm off; the slave reading rises and
// falls smoothly between 0 and 5 N (0.8 s a cycle) while its direction
// turns; velocities are the steps over dt; two elements preloaded.
std::vector<Trajectory> smooth_trajectories(const Workspace& w, Rng& rng, int walks,
                                            int walk_ticks);

}  // namespace vfix::conform
