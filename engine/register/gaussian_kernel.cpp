#include "register/gaussian_kernel.hpp"

#include <algorithm>

#include "register/parallel.hpp"

namespace vfix::reg {

PointsSoA::PointsSoA(const Points& p) {
  const auto n = static_cast<size_t>(p.rows());
  x.resize(n);
  y.resize(n);
  z.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    x[i] = p(r, 0);
    y[i] = p(r, 1);
    z[i] = p(r, 2);
  }
}

namespace {

// One row of the kernel, g(q, b_j) for all j, into out[0, |B|).
void kernel_row(const Vec3& q, const PointsSoA& b, double inv_two_beta2, double* out) noexcept {
  using CArr = Eigen::Map<const Eigen::ArrayXd>;
  const Eigen::Index n = b.size();
  const CArr bx(b.x.data(), n), by(b.y.data(), n), bz(b.z.data(), n);
  // Eigen's exp is vectorised; the libm call in a loop is not.
  Eigen::Map<Eigen::ArrayXd>(out, n) =
      (-((bx - q.x()).square() + (by - q.y()).square() + (bz - q.z()).square()) * inv_two_beta2).exp();
}

}  // namespace

Eigen::MatrixXd gaussian_matrix(const Points& a, const Points& b, double beta, int threads) {
  const PointsSoA bs(b);
  const double inv = 1.0 / (2.0 * beta * beta);
  RowMatrix k(a.rows(), b.rows());
  parallel_for(a.rows(), threads, 64, [&](Eigen::Index begin, Eigen::Index end, int) {
    for (Eigen::Index i = begin; i < end; ++i) kernel_row(a.row(i).transpose(), bs, inv, k.row(i).data());
  });
  return k;
}

Eigen::MatrixXd gaussian_expansion(const Points& z, const Points& centres,
                                   const Eigen::MatrixXd& coeffs, double beta, int threads) {
  const PointsSoA cs(centres);
  const double inv = 1.0 / (2.0 * beta * beta);
  Eigen::MatrixXd out(z.rows(), coeffs.cols());
  // Blocks of rows so the product with the coefficients is one GEMM and the
  // kernel block stays in cache.
  constexpr Eigen::Index kBlock = 64;
  const int workers = parallel_workers(z.rows(), threads, kBlock);
  std::vector<RowMatrix> scratch(static_cast<size_t>(workers), RowMatrix(kBlock, centres.rows()));
  parallel_for(z.rows(), threads, kBlock, [&](Eigen::Index begin, Eigen::Index end, int worker) {
    RowMatrix& kb = scratch[static_cast<size_t>(worker)];
    const Eigen::Index rows = end - begin;
    for (Eigen::Index i = 0; i < rows; ++i)
      kernel_row(z.row(begin + i).transpose(), cs, inv, kb.row(i).data());
    out.middleRows(begin, rows).noalias() = kb.topRows(rows) * coeffs;
  });
  return out;
}

}  // namespace vfix::reg
