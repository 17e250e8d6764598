#include "loop/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace vfix {

std::size_t LatencyHistogram::bucket_count() noexcept {
  return index_of(static_cast<uint64_t>(kHighestNs)) + 1;
}

uint64_t LatencyHistogram::lower_of(std::size_t i) noexcept {
  if (i < kSub) return i;
  const std::size_t shift = (i - kSub) / kSub;
  const uint64_t mantissa = kSub + (i - kSub) % kSub;
  return mantissa << shift;
}

uint64_t LatencyHistogram::upper_of(std::size_t i) noexcept {
  if (i < kSub) return i + 1;
  const std::size_t shift = (i - kSub) / kSub;
  const uint64_t mantissa = kSub + (i - kSub) % kSub;
  return (mantissa + 1) << shift;
}

LatencyHistogram::LatencyHistogram() : counts_(bucket_count(), 0) {}

void LatencyHistogram::reset() noexcept {
  std::fill(counts_.begin(), counts_.end(), 0);
  total_ = 0;
  sum_ns_ = 0;
  min_ns_ = kHighestNs;
  max_ns_ = 0;
}

double LatencyHistogram::mean_ns() const noexcept {
  return total_ ? static_cast<double>(sum_ns_) / static_cast<double>(total_) : 0.0;
}

int64_t LatencyHistogram::percentile_ns(double q) const noexcept {
  if (total_ == 0) return 0;
  if (!(q < 1.0)) return max_ns_;
  if (!(q > 0.0)) return min_ns_;
  auto rank = static_cast<uint64_t>(std::ceil(q * static_cast<double>(total_)));
  rank = std::clamp<uint64_t>(rank, 1, total_);
  uint64_t seen = 0;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    seen += counts_[i];
    if (seen >= rank) {
      // Middle of [lower, upper - 1], the values that land in bucket i.
      const uint64_t mid = (lower_of(i) + upper_of(i) - 1) / 2;
      return std::clamp(static_cast<int64_t>(mid), min_ns_, max_ns_);
    }
  }
  return max_ns_;
}

LatencyStats LatencyHistogram::stats() const noexcept {
  LatencyStats s;
  s.count = total_;
  if (total_ == 0) return s;
  s.min_s = static_cast<double>(min_ns()) * 1e-9;
  s.mean_s = mean_ns() * 1e-9;
  s.p50_s = static_cast<double>(percentile_ns(0.50)) * 1e-9;
  s.p99_s = static_cast<double>(percentile_ns(0.99)) * 1e-9;
  s.p999_s = static_cast<double>(percentile_ns(0.999)) * 1e-9;
  s.max_s = static_cast<double>(max_ns_) * 1e-9;
  return s;
}

std::vector<HistogramBucket> LatencyHistogram::nonempty_buckets() const {
  std::vector<HistogramBucket> out;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    if (counts_[i] == 0) continue;
    out.push_back({static_cast<double>(lower_of(i)) * 1e-9,
                   static_cast<double>(upper_of(i)) * 1e-9, counts_[i]});
  }
  return out;
}

}  // namespace vfix
