// A small deterministic random source for the simulators: xoshiro256** seeded
// through splitmix64, Gaussian samples by Box-Muller. No allocation, no
// global state, identical streams on every platform for a given seed (the
// standard library's distributions are implementation-defined, so they
// would break the simulator's bit-for-bit replay across toolchains).
// Thread: one instance per thread.
#pragma once

#include <cstdint>

namespace vfix::sim {

class Rng {
 public:
  explicit Rng(uint64_t seed) noexcept;

  uint64_t next_u64() noexcept;
  // Uniform on (0, 1]: never 0, so log() in Box-Muller stays finite.
  double uniform_open0() noexcept;
  // Uniform on [0, 1).
  double uniform() noexcept;
  // Standard normal N(0, 1).
  double gaussian() noexcept;

 private:
  uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace vfix::sim
