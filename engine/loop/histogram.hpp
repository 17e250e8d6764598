// A latency histogram the haptic thread can fill without allocating:
// log-linear buckets (HdrHistogram's layout) over 0 ns .. 10 s, exact to 1 ns
// below 128 ns and within 1/128 (0.78 %) of the value above, in one array
// allocated at construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vfix {

struct LatencyStats {
  uint64_t count = 0;
  double min_s = 0;
  double mean_s = 0;
  double p50_s = 0;
  double p99_s = 0;
  double p999_s = 0;
  double max_s = 0;
};

struct HistogramBucket {
  double lower_s = 0;  // inclusive
  double upper_s = 0;  // exclusive
  uint64_t count = 0;
};

class LatencyHistogram {
 public:
  static constexpr int64_t kHighestNs = 10'000'000'000;  // 10 s; larger values clamp

  // [main-thread] Allocates and zero-fills (so pre-faults) every bucket.
  LatencyHistogram();

  // [one writer thread, real-time safe] Negative values count as 0.
  void record(int64_t ns) noexcept {
    const int64_t v = ns < 0 ? 0 : (ns > kHighestNs ? kHighestNs : ns);
    ++counts_[index_of(static_cast<uint64_t>(v))];
    ++total_;
    sum_ns_ += static_cast<uint64_t>(v);
    if (v < min_ns_) min_ns_ = v;
    if (v > max_ns_) max_ns_ = v;
  }

  void reset() noexcept;

  // Reading: after the writer is done (e.g. after joining its thread).
  uint64_t count() const noexcept { return total_; }
  int64_t min_ns() const noexcept { return total_ ? min_ns_ : 0; }
  int64_t max_ns() const noexcept { return max_ns_; }
  double mean_ns() const noexcept;
  // The value at quantile q in [0, 1], to the histogram's resolution: the
  // middle of the bucket holding the ceil(q * count)-th value, clamped to the
  // recorded min and max. 0 when empty.
  int64_t percentile_ns(double q) const noexcept;
  LatencyStats stats() const noexcept;
  std::vector<HistogramBucket> nonempty_buckets() const;

  // The layout, exposed for tests and printing.
  static std::size_t index_of(uint64_t v) noexcept {
    if (v < kSub) return static_cast<std::size_t>(v);
    const int k = 63 - __builtin_clzll(v);  // floor(log2 v) >= kSubBits
    const int shift = k - kSubBits;
    const uint64_t mantissa = v >> shift;  // in [kSub, 2 kSub)
    return kSub + static_cast<std::size_t>(shift) * kSub + static_cast<std::size_t>(mantissa - kSub);
  }
  static uint64_t lower_of(std::size_t i) noexcept;
  static uint64_t upper_of(std::size_t i) noexcept;  // exclusive
  static std::size_t bucket_count() noexcept;

 private:
  static constexpr int kSubBits = 7;
  static constexpr uint64_t kSub = uint64_t{1} << kSubBits;

  std::vector<uint64_t> counts_;
  uint64_t total_ = 0;
  uint64_t sum_ns_ = 0;
  int64_t min_ns_ = kHighestNs;
  int64_t max_ns_ = 0;
};

}  // namespace vfix
