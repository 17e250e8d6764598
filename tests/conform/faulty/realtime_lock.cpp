// Fails realtime-evaluate: evaluate takes a mutex (uncontended, so it never
// waits here; on the haptic thread it could wait behind a logger).
#include <mutex>

#include "faulty_wall.hpp"

namespace {
class FaultyLock final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_realtime_lock";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall that locks a mutex in evaluate.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    std::lock_guard<std::mutex> hold(mutex_);
    return Wall::evaluate(in, out);
  }

 private:
  std::mutex mutex_;
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyLock)
