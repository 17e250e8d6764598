// The few loops of the registration that are worth two cores: chunks of an
// index range handed out dynamically (the truncated E-step's cost per point
// varies with the local density), each worker told its index so it can own
// its accumulators. No pool: a registration calls this a few times per
// iteration, and a thread start (~50 us) is noise next to a chunk.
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

// Calls f(begin, end, worker) for disjoint chunks covering [0, n), worker in
// [0, workers) where workers = parallel_workers(n, threads, chunk). The first
// exception a worker throws is rethrown here after all have joined.
inline int parallel_workers(Eigen::Index n, int threads, Eigen::Index chunk) noexcept {
  const Eigen::Index chunks = (n + chunk - 1) / chunk;
  return static_cast<int>(std::max<Eigen::Index>(1, std::min<Eigen::Index>(threads, chunks)));
}

template <class F>
void parallel_for(Eigen::Index n, int threads, Eigen::Index chunk, F&& f) {
  const int workers = parallel_workers(n, threads, chunk);
  if (workers == 1) {
    if (n > 0) f(Eigen::Index{0}, n, 0);
    return;
  }
  std::atomic<Eigen::Index> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&](int worker) {
    try {
      for (;;) {
        const Eigen::Index begin = next.fetch_add(chunk, std::memory_order_relaxed);
        if (begin >= n) break;
        f(begin, std::min(n, begin + chunk), worker);
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(n, std::memory_order_relaxed);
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
