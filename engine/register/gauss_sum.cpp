#include "register/gauss_sum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "register/gaussian_kernel.hpp"
#include "register/kd_tree.hpp"
#include "register/parallel.hpp"

namespace vfix::reg {
namespace {

constexpr Eigen::Index kChunk = 128;

double outlier_constant(const GaussSumParams& p, Eigen::Index m, Eigen::Index n) {
  if (p.w <= 0) return 0;
  return std::pow(2.0 * std::numbers::pi * p.sigma2, 1.5) * p.w / (1.0 - p.w) *
         static_cast<double>(m) / static_cast<double>(n);
}

// Per worker: P1 and PX accumulated over its x_n, summed after the join.
struct Accumulator {
  std::vector<double> p1, px, py, pz;
  double log_sum = 0;
  explicit Accumulator(Eigen::Index m)
      : p1(static_cast<size_t>(m)), px(static_cast<size_t>(m)), py(static_cast<size_t>(m)),
        pz(static_cast<size_t>(m)) {}
};

// Given the kernel values k (relative to the nearest pair, whose exponent
// `a` = d_min^2 / (2 sigma^2) was factored out), the normaliser of x_n:
// returns 1 / (sum k + c e^a), or 0 when the outlier term swamps it.
double normaliser(double sum_k, double a, double c, double& log_sp, double& pt1) {
  if (c > 0 && a > 700.0) {  // e^a overflows: the uniform term explains x_n alone
    log_sp = std::log(c);
    pt1 = 0;
    return 0;
  }
  const double sp = sum_k + (c > 0 ? c * std::exp(a) : 0.0);
  log_sp = std::log(sp) - a;
  pt1 = sum_k / sp;
  return 1.0 / sp;
}

void reduce(std::vector<Accumulator>& acc, Posterior& out) {
  const auto m = static_cast<Eigen::Index>(acc.front().p1.size());
  out.p1.setZero(m);
  out.px.setZero(m, 3);
  out.log_sum = 0;
  for (const Accumulator& a : acc) {
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto s = static_cast<size_t>(i);
      out.p1[i] += a.p1[s];
      out.px(i, 0) += a.px[s];
      out.px(i, 1) += a.py[s];
      out.px(i, 2) += a.pz[s];
    }
    out.log_sum += a.log_sum;
  }
}

}  // namespace

void posterior_direct(const Points& X, const Points& T, const GaussSumParams& p, Posterior& out) {
  const Eigen::Index m = T.rows(), n = X.rows();
  const PointsSoA t(T);
  const double inv = 1.0 / (2.0 * p.sigma2);
  const double c = outlier_constant(p, m, n);
  const int workers = parallel_workers(n, p.threads, kChunk);
  std::vector<Accumulator> acc(static_cast<size_t>(workers), Accumulator(m));
  std::vector<std::vector<double>> buffers(static_cast<size_t>(workers), std::vector<double>(static_cast<size_t>(m)));
  out.pt1.resize(n);
  parallel_for(n, p.threads, kChunk, [&](Eigen::Index begin, Eigen::Index end, int worker) {
    Accumulator& a = acc[static_cast<size_t>(worker)];
    using Arr = Eigen::Map<Eigen::ArrayXd>;
    using CArr = Eigen::Map<const Eigen::ArrayXd>;
    const CArr tx(t.x.data(), m), ty(t.y.data(), m), tz(t.z.data(), m);
    Arr k(buffers[static_cast<size_t>(worker)].data(), m);
    Arr p1(a.p1.data(), m), px(a.px.data(), m), py(a.py.data(), m), pz(a.pz.data(), m);
    // Eigen's array expressions: its exp and its reductions are vectorised,
    // where a plain loop's sum is not (no reassociation without fast-math).
    for (Eigen::Index i = begin; i < end; ++i) {
      const double x0 = X(i, 0), x1 = X(i, 1), x2 = X(i, 2);
      k = (tx - x0).square() + (ty - x1).square() + (tz - x2).square();
      const double d2min = k.minCoeff();
      k = ((d2min - k) * inv).exp();
      double log_sp = 0, pt1 = 0;
      const double s = normaliser(k.sum(), d2min * inv, c, log_sp, pt1);
      a.log_sum += log_sp;
      out.pt1[i] = pt1;
      if (s == 0) continue;
      p1 += s * k;
      px += (s * x0) * k;
      py += (s * x1) * k;
      pz += (s * x2) * k;
    }
  });
  reduce(acc, out);
}

namespace {

// Squared radius that keeps every pair within the cutoff of the nearest.
double cutoff_radius2(double d2min, const GaussSumParams& p) {
  return d2min + 2.0 * p.sigma2 * std::log(1.0 / p.cutoff);
}

}  // namespace

void posterior_truncated(const Points& X, const Points& T, const GaussSumParams& p, Posterior& out) {
  const Eigen::Index m = T.rows(), n = X.rows();
  const KdTree tree(T);
  const double inv = 1.0 / (2.0 * p.sigma2);
  const double c = outlier_constant(p, m, n);
  const int workers = parallel_workers(n, p.threads, kChunk);
  std::vector<Accumulator> acc(static_cast<size_t>(workers), Accumulator(m));
  std::vector<std::vector<Neighbour>> lists(static_cast<size_t>(workers));
  std::vector<std::vector<double>> kernels(static_cast<size_t>(workers));
  out.pt1.resize(n);
  parallel_for(n, p.threads, kChunk, [&](Eigen::Index begin, Eigen::Index end, int worker) {
    Accumulator& a = acc[static_cast<size_t>(worker)];
    std::vector<Neighbour>& nb = lists[static_cast<size_t>(worker)];
    for (Eigen::Index i = begin; i < end; ++i) {
      const Vec3 x = X.row(i).transpose();
      nb.clear();
      // The cutoff is relative to the nearest pair, so a far x_n keeps the
      // pairs the direct sum would weigh (its nearest among them).
      const Neighbour best = tree.nearest(x);
      tree.radius(x, cutoff_radius2(best.d2, p), nb);
      std::vector<double>& kv = kernels[static_cast<size_t>(worker)];
      kv.resize(nb.size());
      for (size_t j = 0; j < nb.size(); ++j) kv[j] = nb[j].d2;
      Eigen::Map<Eigen::ArrayXd> k(kv.data(), static_cast<Eigen::Index>(kv.size()));
      const double d2min = best.d2;
      k = ((d2min - k) * inv).exp();
      double log_sp = 0, pt1 = 0;
      const double s = normaliser(k.sum(), d2min * inv, c, log_sp, pt1);
      a.log_sum += log_sp;
      out.pt1[i] = pt1;
      if (s == 0) continue;
      for (size_t q = 0; q < nb.size(); ++q) {
        const auto j = static_cast<size_t>(nb[q].index);
        const double v = s * kv[q];
        a.p1[j] += v;
        a.px[j] += v * x.x();
        a.py[j] += v * x.y();
        a.pz[j] += v * x.z();
      }
    }
  });
  reduce(acc, out);
}

double truncated_pair_share(const Points& X, const Points& T, const GaussSumParams& p) {
  const KdTree tree(T);
  const Eigen::Index n = X.rows();
  const Eigen::Index samples = std::min<Eigen::Index>(n, 64);
  std::vector<Neighbour> nb;
  double visited = 0;
  for (Eigen::Index s = 0; s < samples; ++s) {
    const Eigen::Index i = s * n / samples;  // spread over the set
    nb.clear();
    tree.radius(X.row(i).transpose(), cutoff_radius2(0, p), nb);
    visited += static_cast<double>(std::max<size_t>(nb.size(), 1));
  }
  return visited / (static_cast<double>(samples) * static_cast<double>(T.rows()));
}

}  // namespace vfix::reg
