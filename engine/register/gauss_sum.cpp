#include "register/gauss_sum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unordered_map>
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

void check_weights(const GaussSumParams& p, Eigen::Index m) {
  if (p.weights && p.weights->size() != m)
    throw std::invalid_argument("gauss_sum: " + std::to_string(p.weights->size()) + " weights for " +
                                std::to_string(m) + " moving points");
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
  check_weights(p, m);
  const PointsSoA t(T);
  const double inv = 1.0 / (2.0 * p.sigma2);
  const double c = outlier_constant(p, m, n);
  const int workers = parallel_workers(n, p.threads, kChunk);
  const Eigen::VectorXd* omega = p.weights;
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
      if (omega) k *= omega->array();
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

namespace {

// One x_n through the tree on its own: the fallback of the blocked loop below
// for an x_n whose nearest t_m lies beyond the block's candidates' reach.
// Returns the scale s_n of its kernels (0: the outlier term explains it) and
// leaves the kernels in kv, their tree positions in nb.
// `omega`: the weights in tree order, or null.
double truncated_one(const KdTree& tree, const Vec3& x, const GaussSumParams& p, double c, const double* omega,
                     std::vector<Neighbour>& nb, std::vector<double>& kv, double& log_sp, double& pt1) {
  const double inv = 1.0 / (2.0 * p.sigma2);
  nb.clear();
  const double d2min = tree.nearest(x).d2;
  tree.radius(x, cutoff_radius2(d2min, p), nb, true);
  kv.resize(nb.size());
  for (size_t j = 0; j < nb.size(); ++j) kv[j] = nb[j].d2;
  Eigen::Map<Eigen::ArrayXd> k(kv.data(), static_cast<Eigen::Index>(kv.size()));
  k = ((d2min - k) * inv).exp();
  if (omega)
    for (size_t j = 0; j < nb.size(); ++j) kv[j] *= omega[nb[j].index];
  return normaliser(k.sum(), d2min * inv, c, log_sp, pt1);
}

}  // namespace

void posterior_truncated(const Points& X, const Points& T, const GaussSumParams& p, Posterior& out) {
  const Eigen::Index m = T.rows(), n = X.rows();
  check_weights(p, m);
  const KdTree tree(T);
  const double inv = 1.0 / (2.0 * p.sigma2);
  const double c = outlier_constant(p, m, n);
  const double r0_2 = cutoff_radius2(0, p);
  const double r0 = std::sqrt(r0_2);
  // Blocks of consecutive x_n (X comes in Morton order, so a block is a
  // small patch): one tree walk per block, for the leaves within r0 plus the
  // block's radius of its centre, whose points are then every x_n's
  // candidates in a dense, vectorised loop, the direct sum over a subset.
  // The extra candidates beyond an x_n's own cutoff only add exact terms.
  constexpr Eigen::Index kBlock = 16;
  const int workers = parallel_workers(n, p.threads, kChunk);
  struct Work {
    std::vector<double> p1, px, py, pz;  // tree order
    double log_sum = 0;
    std::vector<std::pair<int32_t, int32_t>> ranges;
    std::vector<double> cx, cy, cz, k, a1, ax, ay, az, cw;
    std::vector<Neighbour> nb;
    std::vector<double> kv;
  };
  std::vector<Work> work(static_cast<size_t>(workers));
  for (Work& w : work) {
    w.p1.assign(static_cast<size_t>(m), 0.0);
    w.px.assign(static_cast<size_t>(m), 0.0);
    w.py.assign(static_cast<size_t>(m), 0.0);
    w.pz.assign(static_cast<size_t>(m), 0.0);
  }
  const double* txyz = tree.tree_xyz();
  // The weights in the tree's order, gathered with the coordinates.
  std::vector<double> omega_tree;
  if (p.weights) {
    omega_tree.resize(static_cast<size_t>(m));
    for (int32_t pos = 0; pos < tree.size(); ++pos) omega_tree[static_cast<size_t>(pos)] = (*p.weights)[tree.row_of(pos)];
  }
  const double* omega = p.weights ? omega_tree.data() : nullptr;
  out.pt1.resize(n);
  parallel_for(n, p.threads, kChunk, [&](Eigen::Index begin, Eigen::Index end, int worker) {
    Work& w = work[static_cast<size_t>(worker)];
    using Arr = Eigen::Map<Eigen::ArrayXd>;
    for (Eigen::Index b0 = begin, b1 = begin; b0 < end; b0 = b1) {
      // A block ends at kBlock points or at the first one farther than r0 / 2
      // from where it began (the Morton order jumps now and then), so its
      // candidates stay within about 2 r0 of each of its points.
      b1 = b0 + 1;
      while (b1 < std::min(end, b0 + kBlock) && (X.row(b1) - X.row(b0)).squaredNorm() <= 0.25 * r0_2) ++b1;
      const Eigen::RowVector3d centre = X.middleRows(b0, b1 - b0).colwise().mean();
      const double spread = std::sqrt((X.middleRows(b0, b1 - b0).rowwise() - centre).rowwise().squaredNorm().maxCoeff());
      w.ranges.clear();
      tree.leaves(centre.transpose(), (r0 + spread) * (r0 + spread), w.ranges);
      Eigen::Index count = 0;
      for (const auto& r : w.ranges) count += r.second - r.first;
      const auto sc = static_cast<size_t>(count);
      for (auto* v : {&w.cx, &w.cy, &w.cz, &w.k}) v->resize(sc);
      for (auto* v : {&w.a1, &w.ax, &w.ay, &w.az}) v->assign(sc, 0.0);
      if (omega) w.cw.resize(sc);
      size_t q = 0;
      for (const auto& r : w.ranges)
        for (int32_t pos = r.first; pos < r.second; ++pos, ++q) {
          w.cx[q] = txyz[3 * static_cast<size_t>(pos)];
          w.cy[q] = txyz[3 * static_cast<size_t>(pos) + 1];
          w.cz[q] = txyz[3 * static_cast<size_t>(pos) + 2];
          if (omega) w.cw[q] = omega[pos];
        }
      const Arr cx(w.cx.data(), count), cy(w.cy.data(), count), cz(w.cz.data(), count);
      Arr k(w.k.data(), count), a1(w.a1.data(), count), ax(w.ax.data(), count), ay(w.ay.data(), count),
          az(w.az.data(), count);
      for (Eigen::Index i = b0; i < b1; ++i) {
        const double x0 = X(i, 0), x1 = X(i, 1), x2 = X(i, 2);
        double log_sp = 0, pt1 = 0, s = 0;
        double d2min = std::numeric_limits<double>::infinity();
        if (count > 0) {
          k = (cx - x0).square() + (cy - x1).square() + (cz - x2).square();
          d2min = k.minCoeff();
        }
        // Candidates hold every t_m within r0 of x_n; with the nearest
        // within r0 / sqrt(8) the pairs beyond r0 weigh below cutoff^(7/8)
        // of it. Otherwise x_n goes through the tree on its own.
        if (!(d2min <= 0.125 * r0_2)) {
          s = truncated_one(tree, X.row(i).transpose(), p, c, omega, w.nb, w.kv, log_sp, pt1);
          w.log_sum += log_sp;
          out.pt1[i] = pt1;
          if (s == 0) continue;
          for (size_t j = 0; j < w.nb.size(); ++j) {
            const auto pos = static_cast<size_t>(w.nb[j].index);
            const double v = s * w.kv[j];
            w.p1[pos] += v;
            w.px[pos] += v * x0;
            w.py[pos] += v * x1;
            w.pz[pos] += v * x2;
          }
          continue;
        }
        k = ((d2min - k) * inv).exp();
        if (omega) k *= Eigen::Map<const Eigen::ArrayXd>(w.cw.data(), count);
        s = normaliser(k.sum(), d2min * inv, c, log_sp, pt1);
        w.log_sum += log_sp;
        out.pt1[i] = pt1;
        if (s == 0) continue;
        a1 += s * k;
        ax += (s * x0) * k;
        ay += (s * x1) * k;
        az += (s * x2) * k;
      }
      // The block's sums back into the tree-ordered accumulators, range by
      // range (contiguous on both sides).
      q = 0;
      for (const auto& r : w.ranges) {
        const Eigen::Index len = r.second - r.first;
        const auto qi = static_cast<Eigen::Index>(q);
        Arr(w.p1.data() + r.first, len) += a1.segment(qi, len);
        Arr(w.px.data() + r.first, len) += ax.segment(qi, len);
        Arr(w.py.data() + r.first, len) += ay.segment(qi, len);
        Arr(w.pz.data() + r.first, len) += az.segment(qi, len);
        q += static_cast<size_t>(len);
      }
    }
  });
  out.p1.setZero(m);
  out.px.setZero(m, 3);
  out.log_sum = 0;
  for (const Work& w : work) {
    for (int32_t pos = 0; pos < tree.size(); ++pos) {
      const int32_t j = tree.row_of(pos);
      const auto sp = static_cast<size_t>(pos);
      out.p1[j] += w.p1[sp];
      out.px(j, 0) += w.px[sp];
      out.px(j, 1) += w.py[sp];
      out.px(j, 2) += w.pz[sp];
    }
    out.log_sum += w.log_sum;
  }
}

namespace {

struct Cells {
  Points centre;                   // weighted centroids
  Eigen::VectorXd weight;          // total weight
  Points weighted_sum;             // sum of weight * point
  Eigen::Matrix<double, Eigen::Dynamic, 6> cov;  // weighted covariance: xx yy zz xy xz yz
};

// Grid cells of side h over the weighted points (a hash of the integer cell
// coordinates; the sets are normalised, so 21 bits a coordinate suffice).
Cells bin(const Points& p, const Eigen::VectorXd& w, double h) {
  std::unordered_map<int64_t, int> index;
  index.reserve(static_cast<size_t>(p.rows()));
  std::vector<int> cell_of(static_cast<size_t>(p.rows()));
  const Eigen::RowVector3d lo = p.colwise().minCoeff();
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    int64_t key = 0;
    for (int d = 0; d < 3; ++d)
      key = (key << 21) | (static_cast<int64_t>(std::floor((p(i, d) - lo[d]) / h)) & 0x1FFFFF);
    const auto it = index.emplace(key, static_cast<int>(index.size())).first;
    cell_of[static_cast<size_t>(i)] = it->second;
  }
  const auto c = static_cast<Eigen::Index>(index.size());
  Cells cells;
  cells.weight.setZero(c);
  cells.weighted_sum.setZero(c, 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const int k = cell_of[static_cast<size_t>(i)];
    cells.weight[k] += w[i];
    cells.weighted_sum.row(k) += w[i] * p.row(i);
  }
  cells.centre.resize(c, 3);
  for (Eigen::Index k = 0; k < c; ++k)
    cells.centre.row(k) = cells.weight[k] > 0 ? Eigen::RowVector3d(cells.weighted_sum.row(k) / cells.weight[k])
                                              : Eigen::RowVector3d::Zero();
  cells.cov.setZero(c, 6);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const int k = cell_of[static_cast<size_t>(i)];
    const Eigen::RowVector3d d = p.row(i) - cells.centre.row(k);
    cells.cov.row(k) += w[i] * Eigen::Matrix<double, 1, 6>(d.x() * d.x(), d.y() * d.y(), d.z() * d.z(),
                                                           d.x() * d.y(), d.x() * d.z(), d.y() * d.z());
  }
  for (Eigen::Index k = 0; k < c; ++k)
    if (cells.weight[k] > 0) cells.cov.row(k) /= cells.weight[k];
  return cells;
}

}  // namespace

namespace {

// Gaussians of q against weighted centres, relative to the nearest centre:
// fills k (kernel times weight, for the centres in `ids`, or all) and
// returns d_min^2. Dense and vectorised for few centres; through the tree,
// within the cutoff of the nearest, for many.
struct CellSums {
  const Cells& cells;
  PointsSoA soa;
  std::unique_ptr<KdTree> tree;
  static constexpr Eigen::Index kDense = 256;
  explicit CellSums(const Cells& c) : cells(c), soa(c.centre) {
    if (c.centre.rows() > kDense) tree = std::make_unique<KdTree>(c.centre);
  }
  struct Scratch {
    std::vector<Neighbour> nb;
    std::vector<double> k;
    std::vector<int32_t> ids;
    std::vector<Vec3> g;
  };
  // The second-order correction for the spread of the points in a cell
  // about its centroid (delta, covariance S): with u = q - centroid,
  //   sum_cell w exp(-|u - delta|^2 / 2 s2) ~ W K(u) (1 + (u^T S u / s2 - tr S) / (2 s2))
  //   sum_cell w delta exp(...)            ~ W K(u) S u / s2     (into s.g)
  // (third moments dropped). Applied to the kernels evaluate() left in s.k.
  void second_order(const Vec3& q, double sigma2, Scratch& s, bool want_g) const {
    const size_t count = s.ids.empty() ? static_cast<size_t>(cells.centre.rows()) : s.ids.size();
    if (want_g) s.g.resize(count);
    for (size_t j = 0; j < count; ++j) {
      const Eigen::Index c = s.ids.empty() ? static_cast<Eigen::Index>(j) : s.ids[j];
      const Vec3 u = q - cells.centre.row(c).transpose();
      const auto v = cells.cov.row(c);
      const Vec3 su(v[0] * u.x() + v[3] * u.y() + v[4] * u.z(), v[3] * u.x() + v[1] * u.y() + v[5] * u.z(),
                    v[4] * u.x() + v[5] * u.y() + v[2] * u.z());
      if (want_g) s.g[j] = s.k[j] * su / sigma2;
      s.k[j] *= 1.0 + (u.dot(su) / sigma2 - (v[0] + v[1] + v[2])) / (2.0 * sigma2);
    }
  }
  // Kernel values exp(-(d^2 - d_min^2) / (2 sigma^2)) into s.k, their
  // centres into s.ids (empty: all, in order); returns d_min^2.
  double evaluate(const Vec3& q, const GaussSumParams& p, Scratch& s) const {
    const double inv = 1.0 / (2.0 * p.sigma2);
    if (!tree) {
      const Eigen::Index c = soa.size();
      s.k.resize(static_cast<size_t>(c));
      s.ids.clear();
      using CArr = Eigen::Map<const Eigen::ArrayXd>;
      Eigen::Map<Eigen::ArrayXd> k(s.k.data(), c);
      k = (CArr(soa.x.data(), c) - q.x()).square() + (CArr(soa.y.data(), c) - q.y()).square() +
          (CArr(soa.z.data(), c) - q.z()).square();
      const double d2min = k.minCoeff();
      k = ((d2min - k) * inv).exp();
      return d2min;
    }
    const Neighbour best = tree->nearest(q);
    s.nb.clear();
    // The cells' own error is ~1e-2; a cutoff far below it buys nothing.
    GaussSumParams loose = p;
    loose.cutoff = std::max(p.cutoff, 1e-4);
    tree->radius(q, cutoff_radius2(best.d2, loose), s.nb);
    s.k.resize(s.nb.size());
    s.ids.resize(s.nb.size());
    for (size_t j = 0; j < s.nb.size(); ++j) {
      s.k[j] = s.nb[j].d2;
      s.ids[j] = s.nb[j].index;
    }
    Eigen::Map<Eigen::ArrayXd> k(s.k.data(), static_cast<Eigen::Index>(s.k.size()));
    k = ((best.d2 - k) * inv).exp();
    return best.d2;
  }
};

}  // namespace

void posterior_binned(const Points& X, const Points& T, const GaussSumParams& p, Posterior& out) {
  const Eigen::Index m = T.rows(), n = X.rows();
  check_weights(p, m);
  const double inv = 1.0 / (2.0 * p.sigma2);
  const double c = outlier_constant(p, m, n);
  const double h = p.bin_size * std::sqrt(p.sigma2);

  // Denominators: each x_n against the cells of T (weight = point count,
  // or the sum of the points' mixture weights).
  const Cells ct = bin(T, p.weights ? Eigen::VectorXd(*p.weights) : Eigen::VectorXd(Eigen::VectorXd::Ones(m)), h);
  const CellSums t_cells(ct);
  // 1 / (sum_m k_mn + c) for every x_n, as a log: it weighs the second
  // pass's kernels, which are not relative to x_n's nearest.
  Eigen::VectorXd log_inv_sp(n);
  out.pt1.resize(n);
  const int workers = parallel_workers(n, p.threads, kChunk);
  std::vector<double> log_sums(static_cast<size_t>(workers), 0.0);
  std::vector<CellSums::Scratch> scratch(static_cast<size_t>(std::max(workers, parallel_workers(m, p.threads, kChunk))));
  parallel_for(n, p.threads, kChunk, [&](Eigen::Index begin, Eigen::Index end, int worker) {
    CellSums::Scratch& s = scratch[static_cast<size_t>(worker)];
    for (Eigen::Index i = begin; i < end; ++i) {
      const double d2min = t_cells.evaluate(X.row(i).transpose(), p, s);
      t_cells.second_order(X.row(i).transpose(), p.sigma2, s, false);
      double sum = 0;
      if (s.ids.empty()) {
        sum = Eigen::Map<const Eigen::VectorXd>(s.k.data(), ct.weight.size()).dot(ct.weight);
      } else {
        for (size_t j = 0; j < s.ids.size(); ++j) sum += s.k[j] * ct.weight[s.ids[j]];
      }
      double log_sp = 0, pt1 = 0;
      normaliser(sum, d2min * inv, c, log_sp, pt1);
      log_sums[static_cast<size_t>(worker)] += log_sp;
      out.pt1[i] = pt1;
      log_inv_sp[i] = -log_sp;
    }
  });
  out.log_sum = 0;
  for (double v : log_sums) out.log_sum += v;

  // P1 and PX: each t_m against the cells of X weighted by 1 / sp_n, taken
  // relative to the largest weight so that none overflows; each t_m's sum
  // relative to its nearest cell, scaled back at the end.
  const double log_w_max = log_inv_sp.maxCoeff();
  const Eigen::VectorXd w = (log_inv_sp.array() - log_w_max).exp().matrix();
  const Cells cx = bin(X, w, h);
  const CellSums x_cells(cx);
  out.p1.resize(m);
  out.px.resize(m, 3);
  parallel_for(m, p.threads, kChunk, [&](Eigen::Index begin, Eigen::Index end, int worker) {
    CellSums::Scratch& s = scratch[static_cast<size_t>(worker)];
    for (Eigen::Index j = begin; j < end; ++j) {
      const double d2min = x_cells.evaluate(T.row(j).transpose(), p, s);
      x_cells.second_order(T.row(j).transpose(), p.sigma2, s, true);
      double p1 = 0;
      Eigen::RowVector3d px = Eigen::RowVector3d::Zero();
      if (s.ids.empty()) {
        const Eigen::Map<const Eigen::VectorXd> k(s.k.data(), cx.weight.size());
        p1 = k.dot(cx.weight);
        px = k.transpose() * cx.weighted_sum;
        for (Eigen::Index q = 0; q < cx.weight.size(); ++q) px += cx.weight[q] * s.g[static_cast<size_t>(q)].transpose();
      } else {
        for (size_t q = 0; q < s.ids.size(); ++q) {
          p1 += s.k[q] * cx.weight[s.ids[q]];
          px += s.k[q] * cx.weighted_sum.row(s.ids[q]) + cx.weight[s.ids[q]] * s.g[q].transpose();
        }
      }
      // Back from relative to the nearest cell and to the largest weight;
      // the exponent is bounded (a far t_m underflows to zero, as it should).
      double scale = std::exp(std::min(700.0, log_w_max - d2min * inv));
      if (p.weights) scale *= (*p.weights)[j];
      out.p1[j] = p1 * scale;
      out.px.row(j) = px * scale;
    }
  });
}

Eigen::Index binned_cell_count(const Points& points, const GaussSumParams& p) {
  return bin(points, Eigen::VectorXd::Ones(points.rows()), p.bin_size * std::sqrt(p.sigma2)).weight.size();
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
