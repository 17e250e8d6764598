// A replacement global operator new that counts this thread's allocations
// while an AllocationCounter is alive. It catches operator new, including
// the plugins' (the executable's definition wins over libstdc++'s), not a
// plain malloc; the engine's rtguard covers that.
#include "support.hpp"

#include <cstdlib>
#include <new>

namespace {
thread_local long g_armed = 0;
thread_local long g_count = 0;
}  // namespace

void* operator new(std::size_t size) {
  if (g_armed > 0) ++g_count;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace vfix::plugin::test {
AllocationCounter::AllocationCounter() {
  ++g_armed;
  g_count = 0;
}
AllocationCounter::~AllocationCounter() { --g_armed; }
long AllocationCounter::count() const { return g_count; }
}  // namespace vfix::plugin::test
