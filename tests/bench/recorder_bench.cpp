// Recorder::push, the haptic thread's side of the recorder: with room in
// the ring (the recorder keeps up) and with the ring full (a disk stall:
// the push refuses and counts the drop). The speed target of the timing
// suite's bound (tests/timing/recorder_timing_test.cpp) lives here.
//
//   vfix_recorder_bench [google benchmark flags]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "record/recorder.hpp"

#include "../unit/record/record_support.hpp"

namespace {

using namespace vfix::record;

void BM_RecorderPushWithRoom(benchmark::State& state) {
  test::ScratchDir dir;
  std::string error;
  RecorderOptions o;
  o.ring_capacity = 1 << 14;
  auto rec = Recorder::start(dir / "bench.bag", o, &error);
  if (!rec) {
    state.SkipWithError(error.c_str());
    return;
  }
  const ExplorationSample s = test::sample_at(1, 1.0);
  uint64_t full = 0;
  for (auto _ : state) {
    if (rec->push(s)) continue;
    // The ring filled faster than the recorder drains it (it wakes a few
    // times per flush period): untimed, wait for room. This case measures
    // the push with room; one refusal per ring's worth is noise.
    ++full;
    state.PauseTiming();
    while (!rec->push(s)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    state.ResumeTiming();
  }
  rec->stop(&error);
  state.counters["ring_full"] = static_cast<double>(full);
}
BENCHMARK(BM_RecorderPushWithRoom);

void BM_RecorderPushRingFull(benchmark::State& state) {
  test::ScratchDir dir;
  std::string error;
  RecorderOptions o;
  o.ring_capacity = 64;
  auto rec = Recorder::start(dir / "bench.bag", o, &error);
  if (!rec) {
    state.SkipWithError(error.c_str());
    return;
  }
  const ExplorationSample s = test::sample_at(1, 1.0);
  while (rec->push(s)) {
  }
  for (auto _ : state) benchmark::DoNotOptimize(rec->push(s));
  rec->stop(&error);
  state.counters["dropped"] = static_cast<double>(rec->dropped());
}
BENCHMARK(BM_RecorderPushRingFull);

}  // namespace

BENCHMARK_MAIN();
