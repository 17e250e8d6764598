// Fails realtime-evaluate: evaluate allocates a scratch buffer on the heap
// (through a volatile pointer, so the compiler cannot elide it).
#include <new>

#include "faulty_behavior.hpp"

namespace {
void* (*volatile allocate)(std::size_t) = &::operator new;
void (*volatile release)(void*) noexcept = &::operator delete;

class FaultyAlloc final : public faulty::Follow {
 public:
  static constexpr const char* kName = "faulty_behavior_realtime_alloc";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "Position following that allocates in evaluate.";
  using Follow::Follow;
  void evaluate(const faulty::sdk::BehaviorInput& in, faulty::sdk::BehaviorOutput& out) override {
    void* scratch = allocate(256);
    Follow::evaluate(in, out);
    release(scratch);
  }
};
}  // namespace

VFIX_BEHAVIOR_PLUGIN(FaultyAlloc)
