// The suite's random numbers: SplitMix64, so that a seed replays the same
// samples on every platform and standard library (std:: distributions are
// implementation-defined).
#pragma once

#include <cstdint>
#include <string_view>

namespace vfix::conform {

class Rng {
 public:
  explicit Rng(uint64_t seed) noexcept : state_(seed) {}
  // A stream of its own for each check: the seed mixed with the check id.
  Rng(uint64_t seed, std::string_view stream) noexcept : state_(seed) {
    for (char c : stream) state_ = (state_ ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
    next();
  }

  uint64_t next() noexcept {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // [0, 1)
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  // [0, n)
  uint64_t below(uint64_t n) noexcept { return n == 0 ? 0 : next() % n; }

 private:
  uint64_t state_;
};

}  // namespace vfix::conform
