// Fails realtime-evaluate: evaluate allocates a scratch buffer on the heap
// (through a volatile pointer, so the compiler cannot elide it).
#include <new>

#include "faulty_wall.hpp"

namespace {
void* (*volatile allocate)(std::size_t) = &::operator new;
void (*volatile release)(void*) noexcept = &::operator delete;

class FaultyAlloc final : public faulty::Wall {
 public:
  static constexpr const char* kName = "faulty_realtime_alloc";
  static constexpr const char* kVersion = "1.0.0";
  static constexpr const char* kDescription = "A wall that allocates in evaluate.";
  using Wall::Wall;
  uint32_t evaluate(const faulty::sdk::FixtureInput& in, faulty::sdk::Elements out) override {
    void* scratch = allocate(256);
    const uint32_t n = Wall::evaluate(in, out);
    release(scratch);
    return n;
  }
};
}  // namespace

VFIX_FIXTURE_PLUGIN(FaultyAlloc)
