// Non-rigid coherent point drift on the phantom at 1k, 5k and 20k points:
// X = samples of the deformed phantom surface + 0.05 mm noise, Y = samples of
// the a-priori surface (another sampling), M = N. The fast configuration
// (automatic E-step and Nystrom M-step) against the reference, both run here
// on the same data:
//   1k:  direct E-step (every pair) + exact M-step (Cholesky of the M x M
//        system);
//   5k:  direct E-step + Nystrom M-step at rank 400 (10x the fast one's): the
//        exact M-step is out of reach (M^3 / 3 = 4e10 flops an iteration);
//   20k: truncated E-step at cutoff 1e-14 (the direct one is 4e8 kernels an
//        iteration, ~10 min a registration on this machine; the pairs it
//        drops weigh < 1e-14 of each point's nearest) + Nystrom at rank 300.
//   Each reference's own error (Nystrom rank, cutoff) is measured at the
//   size below it, where both it and the exact method run
//   (docs/registration.md).
// Counters: CPD iterations, RMS against the ground truth D(Y) in mm, RMS
// against the reference's moved set in mm, and the ratio of the two
// configurations' ground-truth RMS. The fast one runs 3 times: report the
// median row. CPU time is the process's (both threads).
//
//   vfix_cpd_bench [--sizes=1000,5000,20000] [--no-reference] [google benchmark flags]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "cpd_test_data.hpp"
#include "register/cpd.hpp"

namespace {

using namespace vfix::reg;

struct Problem {
  Points x, y, truth;
};

struct Options {
  std::vector<long> sizes = {1000, 5000, 20000};
  bool reference = true;
};
Options g_opt;

std::map<long, Problem> g_problems;
std::map<long, CpdResult> g_references;

const Problem& problem(long n) {
  auto it = g_problems.find(n);
  if (it != g_problems.end()) return it->second;
  Problem p;
  p.y = testdata::sample_phantom(n, 11);
  p.truth = testdata::deform(p.y);
  p.x = testdata::add_noise(testdata::deform(testdata::sample_phantom(n, 12)), 0.00005, 13);
  return g_problems.emplace(n, std::move(p)).first->second;
}

// Stiffer than Myronenko's default (beta 2, lambda 2), which folds the thin
// phantom's top onto its bottom from a different sampling (see cpd_test.cpp;
// lambda 10 still did at 20k).
CpdOptions base_options() {
  CpdOptions o;
  o.method = CpdMethod::nonrigid;
  o.beta = 3.0;
  o.lambda = 50.0;
  o.threads = 2;
  return o;
}

CpdOptions reference_options(long n) {
  CpdOptions o = base_options();
  o.e_step = EStep::direct;
  if (n <= 2000) {
    o.low_rank = LowRank::exact;
  } else {
    o.low_rank = LowRank::nystrom;
    o.rank = n <= 5000 ? 400 : 300;
  }
  if (n > 5000) {
    o.e_step = EStep::truncated;
    o.cutoff = 1e-14;
  }
  return o;
}

void set_counters(benchmark::State& state, const CpdResult& r, const Problem& p, const CpdResult* ref) {
  state.counters["cpd_iterations"] = r.iterations;
  state.counters["rms_truth_mm"] = testdata::rms(r.moved, p.truth) * 1e3;
  if (ref) {
    state.counters["rms_vs_ref_mm"] = testdata::rms(r.moved, ref->moved) * 1e3;
    state.counters["truth_ratio"] = testdata::rms(r.moved, p.truth) / testdata::rms(ref->moved, p.truth);
  }
  state.SetLabel(r.e_step_used + "; " + r.m_step_used);
}

void BM_cpd_reference(benchmark::State& state) {
  const long n = state.range(0);
  const Problem& p = problem(n);
  CpdResult r;
  for (auto _ : state) {
    r = cpd_register(p.x, p.y, reference_options(n));
    benchmark::DoNotOptimize(r.moved.data());
  }
  g_references[n] = r;
  set_counters(state, r, p, nullptr);
}

void BM_cpd_fast(benchmark::State& state) {
  const long n = state.range(0);
  const Problem& p = problem(n);
  CpdResult r;
  for (auto _ : state) {
    r = cpd_register(p.x, p.y, base_options());
    benchmark::DoNotOptimize(r.moved.data());
  }
  auto ref = g_references.find(n);
  set_counters(state, r, p, ref == g_references.end() ? nullptr : &ref->second);
}

// The transform applied to 100k points (the model's mesh), from the fast
// 5k registration.
void BM_cpd_apply_100k(benchmark::State& state) {
  const Problem& p = problem(5000);
  const CpdResult r = cpd_register(p.x, p.y, base_options());
  const Points verts = testdata::sample_phantom(100000, 99);
  for (auto _ : state) {
    Points moved = r.transform.apply(verts, 2);
    benchmark::DoNotOptimize(moved.data());
  }
  state.counters["centres"] = static_cast<double>(r.transform.centre_count());
}

std::vector<long> parse_sizes(const char* s) {
  std::vector<long> out;
  while (*s) {
    char* end = nullptr;
    long v = std::strtol(s, &end, 10);
    if (*end == 'k') {
      v *= 1000;
      ++end;
    }
    out.push_back(v);
    s = *end == ',' ? end + 1 : end;
    if (end == s && *s) break;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--sizes=", 8) == 0) {
      g_opt.sizes = parse_sizes(argv[i] + 8);
    } else if (std::strcmp(argv[i], "--no-reference") == 0) {
      g_opt.reference = false;
    } else {
      rest.push_back(argv[i]);
    }
  }
  // The reference first, once per size (it takes minutes at 20k); the fast
  // configuration after it, with repetitions as asked.
  for (long n : g_opt.sizes) {
    if (g_opt.reference)
      benchmark::RegisterBenchmark("cpd_reference", BM_cpd_reference)
          ->Arg(n)->Iterations(1)->Repetitions(1)->Unit(benchmark::kMillisecond)->UseRealTime()
          ->MeasureProcessCPUTime();
    benchmark::RegisterBenchmark("cpd_fast", BM_cpd_fast)
        ->Arg(n)->Iterations(1)->Repetitions(3)->Unit(benchmark::kMillisecond)->UseRealTime()
        ->MeasureProcessCPUTime();
  }
  benchmark::RegisterBenchmark("cpd_apply_100k_points", BM_cpd_apply_100k)
      ->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
