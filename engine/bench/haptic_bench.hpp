// `vfix bench`: the haptic loop measured whole, as a surgeon's session runs
// it: simulated master and slave, surface + curve following on a mesh of
// 10k to 4M triangles, Algorithm 1, at 1 kHz (latency, wake-up jitter,
// deadline misses) and free-running (the highest sustainable rate), for
// each closest-point backend in the same run.
//
// Threads: run_haptic_bench is [main-thread]; it runs each loop on the
// calling thread and builds every model before its loop starts.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "loop/report.hpp"
#include "model/model.hpp"

namespace vfix::plugin {
class Registry;
}

namespace vfix::bench {

struct HapticBenchOptions {
  std::vector<std::size_t> sizes = {10'000, 100'000, 1'000'000, 4'000'000};  // target triangles
  std::vector<model::SurfaceBackend> backends = {model::SurfaceBackend::kCgal,
                                                 model::SurfaceBackend::kEmbree,
                                                 model::SurfaceBackend::kVfix};
  std::vector<std::string> fixtures = {"surface_following", "curve_following"};
  double seconds = 3.0;       // at 1 kHz
  double free_seconds = 1.0;  // free-running
  double rate_hz = 1000;
  bool realtime = true;       // SCHED_FIFO for the 1 kHz runs when permitted
};

struct HapticBenchRow {
  std::size_t triangles = 0;
  std::string backend;
  double build_s = 0;     // model build (mesh structures + backend + curve)
  LoopReport paced;       // at rate_hz
  LoopReport free_run;    // back to back
  double engaged_fraction = 0;  // ticks on which the fixtures returned elements
};

// Runs every (size, backend) pair; `progress` gets a line as each starts.
// Throws std::runtime_error naming the plugin when a fixture or device
// plugin is missing or refuses its parameters.
std::vector<HapticBenchRow> run_haptic_bench(const plugin::Registry& registry,
                                             const HapticBenchOptions& options,
                                             const std::function<void(const std::string&)>& progress);

}  // namespace vfix::bench
