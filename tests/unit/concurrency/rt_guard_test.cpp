// Linked with vfix_rtguard (whole archive): the guard counts exactly what an
// armed thread does, nothing for unarmed threads, and changes no behaviour.
#include "core/rt_guard.hpp"

#include <gtest/gtest.h>
#include <malloc.h>
#include <pthread.h>
#include <semaphore.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <shared_mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/json_writer.hpp"
#include "sanitizer_build.hpp"

namespace {

namespace rt = vfix::rt;

// The optimiser may delete a new/delete pair it can see; this makes the
// pointer observable so the calls really happen.
template <class T>
void escape(T* p) {
  asm volatile("" : : "r"(p) : "memory");
}

// Runs `body` armed on this thread and returns what it counted.
template <class F>
rt::Counts counted(F&& body) {
  rt::reset();
  {
    rt::ScopedArm arm;
    body();
  }
  return rt::counts();
}

rt::Counts allocs(uint64_t a, uint64_t f) { return {a, f, 0, 0}; }

void print(const rt::Counts& c, std::ostream& os) {
  os << "{allocations " << c.allocations << ", frees " << c.frees << ", locks " << c.locks
     << ", throws " << c.throws << "}";
}

}  // namespace

namespace vfix::rt {
void PrintTo(const Counts& c, std::ostream* os) { print(c, *os); }
}  // namespace vfix::rt

namespace {

TEST(RtGuard, IsAvailableWithTheExpectedFeatures) {
  ASSERT_TRUE(rt::available()) << "vfix_rtguard is linked: counting must be found";
  const rt::Features f = rt::features();
  EXPECT_TRUE(f.allocations);
  EXPECT_EQ(f.locks, !vfix::test::kSanitized);
  EXPECT_EQ(f.throws, !vfix::test::kSanitized);
}

TEST(RtGuard, CountsNewAndDeleteExactly) {
  EXPECT_EQ(counted([] {
              int* p = new int(3);
              escape(p);
              delete p;
            }),
            allocs(1, 1));
  EXPECT_EQ(counted([] {
              auto* p = new double[16];
              escape(p);
              delete[] p;
            }),
            allocs(1, 1));
  EXPECT_EQ(counted([] {
              struct alignas(128) Wide {
                char c[128];
              };
              auto* p = new Wide;
              escape(p);
              EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 128, 0u);
              delete p;
            }),
            allocs(1, 1));
  EXPECT_EQ(counted([] {
              int* p = new (std::nothrow) int(1);
              escape(p);
              delete p;
            }),
            allocs(1, 1));
  EXPECT_EQ(counted([] {
              int* p = nullptr;
              delete p;  // deleting null frees nothing
            }),
            allocs(0, 0));
}

TEST(RtGuard, CountsTheMallocFamilyExactly) {
  EXPECT_EQ(counted([] {
              void* p = std::malloc(100);
              escape(p);
              std::free(p);
            }),
            allocs(1, 1));
  EXPECT_EQ(counted([] {
              void* p = std::calloc(10, 10);
              escape(p);
              std::free(p);
            }),
            allocs(1, 1));
  // TSan's runtime (gcc 12) runs no malloc hook for these two, only the
  // free hook: a known blind spot of the sanitizer build, checked here so
  // that a change in either direction is noticed.
  const rt::Counts aligned = vfix::test::kTsan ? allocs(0, 1) : allocs(1, 1);
  EXPECT_EQ(counted([] {
              void* p = std::aligned_alloc(64, 256);
              escape(p);
              std::free(p);
            }),
            aligned);
  EXPECT_EQ(counted([] {
              void* p = nullptr;
              EXPECT_EQ(posix_memalign(&p, 64, 100), 0);
              escape(p);
              std::free(p);
            }),
            aligned);
  // realloc(NULL) allocates; a growing realloc may move (counted as both);
  // realloc to the same block's free at the end.
  EXPECT_EQ(counted([] {
              void* p = std::realloc(nullptr, 16);
              escape(p);
              p = std::realloc(p, 1 << 20);
              escape(p);
              std::free(p);
            }),
            allocs(2, 2));
  EXPECT_EQ(counted([] { std::free(nullptr); }), allocs(0, 0));
}

TEST(RtGuard, CountsVectorGrowthExactly) {
  EXPECT_EQ(counted([] {
              std::vector<int> v;
              v.push_back(1);
              escape(v.data());
            }),
            allocs(1, 1));
  // libstdc++ doubles from 1: capacities 1, 2, 4 for three elements.
  EXPECT_EQ(counted([] {
              std::vector<int> v;
              for (int i = 0; i < 3; ++i) v.push_back(i);
              escape(v.data());
            }),
            allocs(3, 3));
  std::vector<int> reserved;
  reserved.reserve(64);
  EXPECT_EQ(counted([&] {
              for (int i = 0; i < 64; ++i) reserved.push_back(i);
              escape(reserved.data());
            }),
            allocs(0, 0))
      << "within capacity: no allocation";
}

TEST(RtGuard, CountsAllocationsMadeInsideSharedLibraries) {
  // libvfix.so and libstdc++.so call operator new through the executable's
  // exported symbols: proof that plugins are seen too.
  const rt::Counts c = counted([] {
    vfix::JsonWriter json;
    json.begin_object().field("key", "a value long enough to leave the small-string buffer").end_object();
    escape(json.str().data());
  });
  EXPECT_GE(c.allocations, 1u);
  EXPECT_EQ(c.allocations, c.frees);
  const rt::Counts s = counted([] {
    std::string a(100, 'x');
    escape(a.data());
  });
  EXPECT_EQ(s, allocs(1, 1));
}

TEST(RtGuard, CountsLocksExactly) {
  if (!rt::features().locks) GTEST_SKIP() << "lock counting is unavailable under sanitizers (TSan/ASan intercept the same symbols)";
  std::mutex m;
  EXPECT_EQ(counted([&] {
              m.lock();
              m.unlock();
            }).locks,
            1u);
  EXPECT_EQ(counted([&] {
              std::lock_guard<std::mutex> g(m);
            }).locks,
            1u);
  EXPECT_EQ(counted([&] {
              if (m.try_lock()) m.unlock();
            }).locks,
            1u);
  std::shared_mutex sm;
  EXPECT_EQ(counted([&] {
              sm.lock_shared();
              sm.unlock_shared();
              sm.lock();
              sm.unlock();
            }).locks,
            2u);
  sem_t sem;
  ASSERT_EQ(sem_init(&sem, 0, 1), 0);
  EXPECT_EQ(counted([&] {
              sem_wait(&sem);
              sem_post(&sem);
            }).locks,
            1u);
  sem_destroy(&sem);
}

TEST(RtGuard, CountsThrowsExactly) {
  if (!rt::features().throws) GTEST_SKIP() << "throw counting is unavailable under sanitizers (ASan intercepts __cxa_throw)";
  rt::Counts c = counted([] {
    try {
      throw 42;
    } catch (int v) {
      EXPECT_EQ(v, 42);
    }
  });
  EXPECT_EQ(c.throws, 1u);
  EXPECT_EQ(c.allocations, 1u) << "the exception object";
  EXPECT_EQ(c.frees, 1u);
  c = counted([] {
    try {
      try {
        throw 1;
      } catch (...) {
        throw;
      }
    } catch (...) {
    }
  });
  EXPECT_EQ(c.throws, 2u) << "a rethrow is a throw";
  // A throw from inside libstdc++.so.
  c = counted([] {
    std::vector<int> v;
    try {
      escape(&v.at(3));
    } catch (const std::out_of_range&) {
    }
  });
  EXPECT_EQ(c.throws, 1u);
}

TEST(RtGuard, UnarmedCallsAreNotCounted) {
  rt::reset();
  int* p = new int(1);
  escape(p);
  delete p;
  std::mutex m;
  m.lock();
  m.unlock();
  try {
    throw 1;
  } catch (...) {
  }
  EXPECT_EQ(rt::counts(), rt::Counts{});
}

TEST(RtGuard, ArmingNests) {
  rt::reset();
  rt::arm();
  rt::arm();
  rt::disarm();
  int* p = new int(1);  // still armed once
  escape(p);
  delete p;
  rt::disarm();
  int* q = new int(2);  // disarmed
  escape(q);
  delete q;
  rt::disarm();  // extra disarm is harmless
  EXPECT_EQ(rt::counts(), allocs(1, 1));
}

TEST(RtGuard, CountsArePerThread) {
  constexpr int kEach = 1000;
  std::atomic<int> ready{0};
  rt::Counts armed_counts, unarmed_counts;
  auto work = [&](bool arm, rt::Counts& out) {
    rt::reset();
    ++ready;
    while (ready.load() < 2) {
    }
    if (arm) rt::arm();
    for (int i = 0; i < kEach; ++i) {
      int* p = new int(i);
      escape(p);
      delete p;
    }
    if (arm) rt::disarm();
    out = rt::counts();
  };
  std::thread a(work, true, std::ref(armed_counts));
  std::thread b(work, false, std::ref(unarmed_counts));
  a.join();
  b.join();
  EXPECT_EQ(armed_counts, allocs(kEach, kEach));
  EXPECT_EQ(unarmed_counts, rt::Counts{});
}

TEST(RtGuard, ProgramBehaviourIsUnchanged) {
  rt::ScopedArm arm;  // armed or not, results must be the same
  auto* bytes = static_cast<unsigned char*>(std::calloc(64, 4));
  ASSERT_NE(bytes, nullptr);
  for (int i = 0; i < 256; ++i) ASSERT_EQ(bytes[i], 0) << "calloc zeroes";
  std::memset(bytes, 0xab, 256);
  bytes = static_cast<unsigned char*>(std::realloc(bytes, 1 << 16));
  ASSERT_NE(bytes, nullptr);
  for (int i = 0; i < 256; ++i) ASSERT_EQ(bytes[i], 0xab) << "realloc keeps contents";
  EXPECT_GE(malloc_usable_size(bytes), std::size_t{1} << 16);
  std::free(bytes);

  void* p = nullptr;
  // ASan treats a bad alignment as a bug report, not an EINVAL.
  if (!vfix::test::kSanitized) {
    EXPECT_EQ(posix_memalign(&p, 3, 16), EINVAL);
  }
  EXPECT_EQ(posix_memalign(&p, 4096, 16), 0);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 4096, 0u);
  std::free(p);
  void* a = std::aligned_alloc(256, 512);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a) % 256, 0u);
  std::free(a);

  std::string s;
  for (int i = 0; i < 1000; ++i) s += std::to_string(i);
  EXPECT_EQ(s.size(), 2890u);

  try {
    throw std::runtime_error("kept message");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "kept message");
  }

  // Mutexes still exclude each other across threads.
  std::mutex m;
  long counter = 0;
  auto bump = [&] {
    for (int i = 0; i < 20000; ++i) {
      std::lock_guard<std::mutex> g(m);
      ++counter;
    }
  };
  std::thread t1(bump), t2(bump);
  t1.join();
  t2.join();
  EXPECT_EQ(counter, 40000);
}

TEST(RtGuard, NothrowNewReturnsNullOnExhaustion) {
  if (vfix::test::kSanitized) GTEST_SKIP() << "sanitizer allocators abort on absurd sizes by default";
  void* p = ::operator new(std::size_t{1} << 62, std::nothrow);
  EXPECT_EQ(p, nullptr);
  EXPECT_THROW(static_cast<void>(::operator new(std::size_t{1} << 62)), std::bad_alloc);
}

}  // namespace
