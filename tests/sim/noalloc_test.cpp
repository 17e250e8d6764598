// Nothing the haptic thread calls allocates: read and write of both
// simulated devices, the wall's evaluate and Algorithm 1, for whole runs.
// The global operator new is replaced in this executable (and so in the
// plugins it loads, which bind to it) and counts while armed.
#include "plugin_harness.hpp"
#include "teleop_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_armed{false};

void* counted(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace vfix::simtest {
namespace {

class Armed {
 public:
  Armed() {
    g_allocations = 0;
    g_armed = true;
  }
  ~Armed() { g_armed = false; }
  long count() const { return g_allocations.load(); }
};

// Keeps the optimiser from removing a new/delete pair.
template <class T>
T* escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
  return p;
}

TEST(NoAlloc, TheGuardCounts) {
  long n = 0;
  {
    Armed guard;
    delete escape(new int(3));
    n = guard.count();
  }
  EXPECT_EQ(n, 1);
}

TEST(NoAlloc, MasterWallRenderLoop) {
  Library mlib(sim_master_path()), wlib(wall_path());
  Values mv(mlib.descriptor());
  mv.set("trajectory", std::string("press"));
  Device master(mlib, mv);
  Fixture wall(wlib, Values(wlib.descriptor()));
  master.start();
  vfix_device_state s = blank_state();
  ASSERT_EQ(master.read(0.0, s), VFIX_RW_OK);  // first read outside, as the engine does
  long n = 0;
  {
    Armed guard;
    run_master_loop(master, &wall, 1000.0, 1, 3000, [](const TickSample&) {});
    n = guard.count();
  }
  EXPECT_EQ(n, 0);
}

TEST(NoAlloc, SlaveServoCpAndAdmittance) {
  Library lib(sim_slave_path());
  Device slave(lib, Values(lib.descriptor()));
  slave.start();
  vfix_device_state s = blank_state();
  vfix_device_command cp = servo_cp(Vec3(0.01, 0, 0));
  vfix_device_command adm = blank_command();
  adm.mode = VFIX_CMD_ADMITTANCE;
  store(Vec3(0, 0, -1), adm.n_d_W);
  adm.f_des = 1.0;
  adm.admittance_gain = 0.002;
  ASSERT_EQ(slave.read(0.0, s), VFIX_RW_OK);
  long n = 0;
  int bad = 0;
  {
    Armed guard;
    for (long k = 1; k < 4000; ++k) {
      const double t = static_cast<double>(k) / 1000.0;
      bad += slave.read(t, s) != VFIX_RW_OK;
      bad += slave.write(t, k < 2000 ? cp : adm) != VFIX_RW_OK;
    }
    n = guard.count();
  }
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(n, 0);
}

}  // namespace
}  // namespace vfix::simtest
