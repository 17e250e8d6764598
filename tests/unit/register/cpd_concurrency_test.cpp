// Coherent point drift's worker threads and its lack of shared state, for
// the TSan preset: every E-step and M-step on two threads, and two
// registrations at once on two more.
#include <gtest/gtest.h>

#include <thread>

#include "cpd_test_data.hpp"
#include "register/cpd.hpp"

namespace vfix::reg {
namespace {

CpdResult run(EStep e, LowRank lr, int threads) {
  const Points y = testdata::sample_phantom(150, 31);
  const Points x = testdata::add_noise(testdata::deform(testdata::sample_phantom(160, 32)), 5e-5, 33);
  CpdOptions o;
  o.beta = 2.0;
  o.lambda = 10.0;
  o.e_step = e;
  o.low_rank = lr;
  o.threads = threads;
  o.max_iterations = 8;
  return cpd_register(x, y, o);
}

TEST(CpdConcurrency, EveryStepOnTwoThreadsMatchesOne) {
  for (const EStep e : {EStep::direct, EStep::truncated, EStep::binned, EStep::automatic}) {
    for (const LowRank lr : {LowRank::exact, LowRank::nystrom}) {
      const CpdResult one = run(e, lr, 1);
      const CpdResult two = run(e, lr, 2);
      EXPECT_LT(testdata::rms(one.moved, two.moved), 1e-12) << to_string(e);
      const Points other = testdata::sample_phantom(600, 34);
      EXPECT_LT(testdata::rms(one.transform.apply(other, 1), two.transform.apply(other, 2)), 1e-12);
    }
  }
}

TEST(CpdConcurrency, TwoRegistrationsAtOnce) {
  const CpdResult alone = run(EStep::automatic, LowRank::nystrom, 2);
  CpdResult a, b;
  std::thread ta([&] { a = run(EStep::automatic, LowRank::nystrom, 2); });
  std::thread tb([&] { b = run(EStep::automatic, LowRank::nystrom, 2); });
  ta.join();
  tb.join();
  EXPECT_EQ(testdata::rms(a.moved, alone.moved), 0.0);
  EXPECT_EQ(testdata::rms(b.moved, alone.moved), 0.0);
}

}  // namespace
}  // namespace vfix::reg
