// Not a check of its own: the runner's. Never returns for a position more
// than 1 km away, so finite-output's child must be killed at the timeout.
#include <chrono>
#include <thread>

#include "faulty_wall.hpp"

namespace {
class FaultyHang final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_hang";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall that hangs on a huge position.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    if (std::isfinite(in.p_WT.x()) && std::abs(in.p_WT.x()) > 1e3)
      for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return Wall::evaluate(in, out);
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyHang)
