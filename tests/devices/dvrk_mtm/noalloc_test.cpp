// read() and write() of dvrk_mtm neither allocate nor lock nor throw, in
// every path: states, faults, a second streamer, far-future Timestamps, the
// exact element, the fallback stream, zero, and the silence watchdog (counted by the vfix_rtguard interposer this
// executable carries; counts are per thread, so the emulator's own thread
// does not count).
#include "mtm_rig.hpp"

#include "core/rt_guard.hpp"

#include <gtest/gtest.h>

namespace vfix::mtmtest {
namespace {

// Keeps the optimiser from removing a new/delete pair.
template <class T>
T* escape(T* p) {
  asm volatile("" : : "g"(p) : "memory");
  return p;
}

TEST(DvrkMtmRealtime, TheGuardCounts) {
  ASSERT_TRUE(rt::available());
  rt::reset();
  {
    rt::ScopedArm armed;
    delete escape(new int(3));
  }
  EXPECT_EQ(rt::counts().allocations, 1u);
}

TEST(DvrkMtmRealtime, ReadAndWriteNeitherAllocateNorLock) {
  ASSERT_TRUE(rt::available()) << "the test links the interposer; counting must work";
  Rig rig;
  rig.start();
  const vfix_vf_element el = spring_at(rig.emu().position(), 150);
  const vfix_device_command exact = servo_ci({el}, Vec3::Zero());
  const vfix_device_command two = servo_ci({el, el}, Vec3(1, 2, 3));
  const vfix_device_command none = simtest::blank_command();
  const vfix_device_command cf = simtest::servo_cf(Vec3(0, 0, 30));
  vfix_device_state s = simtest::blank_state();
  rig.emu().corrupt_next(20);
  rig.emu().oversize_next(20);
  rig.emu().nan_next(20);
  // The attacks' paths too: a second streamer (refused, its note written on
  // this thread), far-future Timestamps.
  std::string error;
  ASSERT_TRUE(rig.emu().start_hijack(Vec3(0, 0, -0.05), error)) << error;
  rig.emu().far_future_next(20);
  rt::reset();
  for (int i = 0; i < 3000; ++i) {
    const double t = rig.now();
    const vfix_device_command& c = i % 4 == 0 ? exact : i % 4 == 1 ? two : i % 4 == 2 ? cf : none;
    if (i == 1500) rig.emu().set_silent(true);
    if (i == 2500) rig.emu().set_silent(false);
    {
      rt::ScopedArm armed;
      rig.dev().read(t, s);
      rig.dev().write(t, c);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  const rt::Counts counts = rt::counts();
  EXPECT_EQ(counts.allocations, 0u);
  EXPECT_EQ(counts.frees, 0u);
  if (rt::features().locks) {
    EXPECT_EQ(counts.locks, 0u);
  }
  if (rt::features().throws) {
    EXPECT_EQ(counts.throws, 0u);
  }
  const vfix_device_link_stats st = rig.stats();
  EXPECT_GT(st.rejected[VFIX_REJECT_MALFORMED], 0u);
  EXPECT_GT(st.rejected[VFIX_REJECT_OVERSIZE], 0u);
  EXPECT_GT(st.rejected[VFIX_REJECT_VALUE], 0u);
  EXPECT_GT(st.rejected[VFIX_REJECT_FOREIGN_SENDER], 0u);
  EXPECT_GE(st.silent_trips, 1u);
  EXPECT_GT(st.fallbacks, 0u);
}

}  // namespace
}  // namespace vfix::mtmtest
