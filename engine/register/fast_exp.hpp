// exp(x) for x <= 0 that the compiler vectorises: the E-step and the kernel
// sums spend their time in exp, and the libm call stays scalar. Range
// reduction x = n ln2 + r, |r| <= ln2 / 2, a degree-12 Taylor polynomial for
// e^r (truncation below 2e-16 relative) and 2^n built in the exponent bits.
// Relative error under 1e-15 on [-708, 0] (tested); below -708 it returns
// 2^-1022 times a number below 1, never a denormal or a NaN, which every caller
// treats as zero next to the terms that matter.
// Threads: [any]; pure.
#pragma once

#include <bit>
#include <cstdint>

namespace vfix::reg {

inline double exp_nonpositive(double x) noexcept {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShifter = 6755399441055744.0;  // 1.5 * 2^52: rounds to an integer in the low bits
  x = x < -708.0 ? -708.0 : x;
  const double shifted = x * kLog2e + kShifter;
  const double n = shifted - kShifter;
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  double p = 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const int64_t ni = std::bit_cast<int64_t>(shifted) - std::bit_cast<int64_t>(kShifter);
  const double two_n = std::bit_cast<double>((ni + 1023) << 52);
  return p * two_n;
}

}  // namespace vfix::reg
