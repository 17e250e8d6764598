// The registration benchmark's runner (engine/regbench/runner.hpp): cases run
// on several threads give the same figures, bit for bit, as one at a time,
// in the same order, reported on the calling thread; a case that cannot be
// built stops the run with its error instead of hanging it. Concurrent rigid
// starts are the point: each seeds NLopt's generator (thread-local in
// Debian's libnlopt), so two at once must still replay. Also run by the
// TSan preset (label concurrency).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../concurrency/sanitizer_build.hpp"
#include "regbench/runner.hpp"

namespace vfix::regbench {
namespace {

BenchOptions small_run() {
  BenchOptions o;
  o.cases = 2;
  // Small organs (1 280 triangles at level 3, 320 at level 2) and few
  // points: the registrations are real, the sizes are CI's.
  o.case_options.mesh_level = test::kSanitized ? 2 : 3;
  o.case_options.points = test::kSanitized ? 200 : 500;
  // The rigid start is the one that touches process-wide state (NLopt's
  // generator); the surface fit runs after it, in plain builds only.
  o.methods = {Method::identity, Method::rigid};
  if (!test::kSanitized) o.methods.push_back(Method::surface);
  o.threads = 1;
  return o;
}

struct Seen {
  int index;
  Method method;
  std::thread::id thread;
};

std::vector<CaseResult> run(const BenchOptions& o, std::vector<Seen>* seen) {
  return run_registration_bench(o, [&](const CaseResult& r) {
    seen->push_back({r.spec.index, r.method, std::this_thread::get_id()});
  });
}

TEST(RegbenchRunner, CasesOnTwoThreadsGiveTheFiguresOfOneAtATimeInCaseOrder) {
  BenchOptions o = small_run();
  o.jobs = 1;
  std::vector<Seen> seen1, seen2;
  const std::vector<CaseResult> one = run(o, &seen1);
  o.jobs = 2;
  const std::vector<CaseResult> two = run(o, &seen2);
  const size_t m = o.methods.size();
  ASSERT_EQ(one.size(), 2 * m);
  ASSERT_EQ(two.size(), one.size());
  ASSERT_EQ(seen2.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i) {
    SCOPED_TRACE("result " + std::to_string(i));
    // Case-major, each case's methods in the options' order.
    EXPECT_EQ(two[i].spec.index, static_cast<int>(i / m));
    EXPECT_EQ(two[i].method, o.methods[i % m]);
    EXPECT_EQ(seen2[i].index, two[i].spec.index);
    EXPECT_EQ(seen2[i].method, two[i].method);
    EXPECT_EQ(seen2[i].thread, std::this_thread::get_id());
    EXPECT_TRUE(two[i].error.empty()) << two[i].error;
    // Bit for bit: == on doubles, not a tolerance.
    EXPECT_EQ(two[i].judgement.after.in.rms, one[i].judgement.after.in.rms);
    EXPECT_EQ(two[i].judgement.after.out.rms, one[i].judgement.after.out.rms);
    EXPECT_EQ(two[i].start_status, one[i].start_status);
    EXPECT_EQ(two[i].trustworthy, one[i].trustworthy);
    EXPECT_EQ(two[i].start_cost, one[i].start_cost);
    EXPECT_EQ(two[i].placement_cost_ratio, one[i].placement_cost_ratio);
  }
  // The registrations did something (else equal figures would prove
  // nothing): the starts moved the model and were weighed against the
  // a-priori pose (rigid keeps the a-priori pose on case 0's bend, so its
  // figures there are the a priori's; the start's cost is what must agree).
  EXPECT_EQ(one[1].start_status, "converged");
  EXPECT_GT(one[1].start_cost, 0);
  EXPECT_GT(one[1].placement_cost_ratio, 0);
  EXPECT_GT(one[1 + m].start_cost, 0);
  // The surface fit (plain builds) moves the region whichever pose it keeps.
  if (m > 2) {
    EXPECT_NE(one[2].judgement.after.in.rms, one[2].judgement.before.in.rms);
  }
  // CPU time only one case at a time (else it is the other cases' too).
  EXPECT_GT(one[1].cpu_seconds, 0);
  EXPECT_TRUE(std::isnan(two[1].cpu_seconds));
}

TEST(RegbenchRunner, ThreadsDefaultToOneWhenCasesRunInParallel) {
  BenchOptions o;
  o.jobs = 2;
  EXPECT_EQ(registration_threads(o), 1);
  o.jobs = 1;
  EXPECT_EQ(registration_threads(o), 2);
  o.threads = 3;
  EXPECT_EQ(registration_threads(o), 3);
  // A case replayed alone keeps the full run's threads (jobs as asked).
  o = BenchOptions{};
  o.only_case = 7;
  EXPECT_EQ(registration_threads(o), 1);
  EXPECT_FALSE(timing_conditions(o));
  o.jobs = 1;
  o.case_options.points = kTimingPoints;
  EXPECT_TRUE(timing_conditions(o));
  o.threads = 1;
  EXPECT_FALSE(timing_conditions(o));
}

TEST(RegbenchRunner, ACaseThatCannotBeBuiltStopsTheRunWithItsError) {
  BenchOptions o = small_run();
  o.methods = {Method::identity};
  o.cases = 5;
  o.case_options.coverage_min = 0.7;  // above coverage_max: make_case refuses
  for (int jobs : {1, 2}) {
    o.jobs = jobs;
    EXPECT_THROW(run_registration_bench(o), std::invalid_argument) << "jobs " << jobs;
  }
}

TEST(RegbenchRunner, AThrowingCallbackStopsTheWorkers) {
  BenchOptions o = small_run();
  o.methods = {Method::identity};
  o.cases = 4;
  o.jobs = 2;
  int calls = 0;
  EXPECT_THROW(run_registration_bench(o,
                                      [&](const CaseResult&) {
                                        ++calls;
                                        throw std::runtime_error("stop");
                                      }),
               std::runtime_error);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace vfix::regbench
