// The few loops of the registration that are worth two cores: chunks of an
// index range dealt round-robin (chunk c to worker c mod workers), each
// worker told its index so it can own its accumulators. Round-robin rather
// than first-come: which points a worker sums is then fixed, so its partial
// sums, and the result, are the same on every run (a work queue balanced
// the truncated E-step no better on the Morton-ordered sets, and made the
// last bits depend on the scheduler). No pool: a registration calls this a
// few times per iteration, and a thread start (~50 us) is noise next to a
// chunk.
// Threads: [modeler]; f runs on the caller and on threads - 1 new threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <Eigen/Core>

namespace vfix::reg {

// Calls f(begin, end, worker) for disjoint chunks of at most `chunk` indices
// covering [0, n) (on one thread too: callers size scratch by it), worker in
// [0, workers) where workers = parallel_workers(n, threads, chunk). The first
// exception a worker throws is rethrown here after all have joined.
inline int parallel_workers(Eigen::Index n, int threads, Eigen::Index chunk) noexcept {
  const Eigen::Index chunks = (n + chunk - 1) / chunk;
  return static_cast<int>(std::max<Eigen::Index>(1, std::min<Eigen::Index>(threads, chunks)));
}

template <class F>
void parallel_for(Eigen::Index n, int threads, Eigen::Index chunk, F&& f) {
  const int workers = parallel_workers(n, threads, chunk);
  if (workers == 1) {  // the same chunks, on the caller alone
    for (Eigen::Index begin = 0; begin < n; begin += chunk) f(begin, std::min(n, begin + chunk), 0);
    return;
  }
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&](int worker) {
    try {
      for (Eigen::Index begin = worker * chunk; begin < n && !failed.load(std::memory_order_relaxed);
           begin += workers * chunk)
        f(begin, std::min(n, begin + chunk), worker);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed.store(true, std::memory_order_relaxed);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(workers - 1));
  for (int w = 1; w < workers; ++w) pool.emplace_back(run, w);
  run(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace vfix::reg
