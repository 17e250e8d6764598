#include "register/low_rank_kernel.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>

#include "register/gaussian_kernel.hpp"

namespace vfix::reg {

std::vector<int> farthest_point_sample(const Points& Y, int k) {
  const Eigen::Index m = Y.rows();
  k = static_cast<int>(std::min<Eigen::Index>(k, m));
  std::vector<int> picked;
  picked.reserve(static_cast<size_t>(k));
  if (k <= 0) return picked;
  const Eigen::RowVector3d centroid = Y.colwise().mean();
  Eigen::Index first = 0;
  (Y.rowwise() - centroid).rowwise().squaredNorm().minCoeff(&first);
  Eigen::VectorXd d2 = Eigen::VectorXd::Constant(m, std::numeric_limits<double>::infinity());
  Eigen::Index next = first;
  for (int s = 0; s < k; ++s) {
    picked.push_back(static_cast<int>(next));
    d2 = d2.cwiseMin((Y.rowwise() - Y.row(next)).rowwise().squaredNorm());
    d2.maxCoeff(&next);
  }
  return picked;
}

LowRankKernel nystrom_kernel(const Points& Y, double beta, int k, int threads) {
  const std::vector<int> idx = farthest_point_sample(Y, k);
  LowRankKernel lr;
  lr.landmarks.resize(static_cast<Eigen::Index>(idx.size()), 3);
  for (size_t i = 0; i < idx.size(); ++i) lr.landmarks.row(static_cast<Eigen::Index>(i)) = Y.row(idx[i]);
  const Eigen::MatrixXd gll = gaussian_matrix(lr.landmarks, lr.landmarks, beta, 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gll);
  const Eigen::VectorXd& s = eig.eigenvalues();  // ascending
  const double floor = 1e-12 * s.maxCoeff();
  Eigen::Index first = 0;
  while (first < s.size() && s[first] <= floor) ++first;
  const Eigen::Index r = s.size() - first;
  lr.to_coeff = eig.eigenvectors().rightCols(r) * s.tail(r).cwiseSqrt().cwiseInverse().asDiagonal();
  lr.phi = gaussian_matrix(Y, lr.landmarks, beta, threads) * lr.to_coeff;
  return lr;
}

}  // namespace vfix::reg
