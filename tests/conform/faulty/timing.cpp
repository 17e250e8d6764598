// Fails timing (under --strict; WARNs at level 1): every 20th evaluate
// spins for 200 us, so the 99th percentile is 200 us.
#include <chrono>

#include "faulty_wall.hpp"

namespace {
class FaultySlow final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_timing";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall that sometimes spins for 200 us.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    if (++calls_ % 20 == 0) {
      const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      while (std::chrono::steady_clock::now() < end) {
      }
    }
    return Wall::evaluate(in, out);
  }

 private:
  uint64_t calls_ = 0;
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultySlow)
