// Dense blocks of the Gaussian kernel g(a, b) = exp(-|a - b|^2 / (2 beta^2))
// and kernel expansions sum_j g(z, c_j) a_j: the non-rigid transform applied
// to any points, the Nystrom factor G(Y, L), the exact G of small sets.
// Threads: [any] unless a `threads` argument starts workers ([modeler]).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "register/cpd_transform.hpp"

namespace vfix::reg {

// Structure-of-arrays copy of a point set, for loops that vectorise.
struct PointsSoA {
  std::vector<double> x, y, z;
  PointsSoA() = default;
  explicit PointsSoA(const Points& p);
  Eigen::Index size() const noexcept { return static_cast<Eigen::Index>(x.size()); }
};

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// K(i, j) = g(a_i, b_j), |A| x |B|. [modeler]
Eigen::MatrixXd gaussian_matrix(const Points& a, const Points& b, double beta, int threads);

// out(i, :) = sum_j g(z_i, c_j) coeffs(j, :). [modeler]
Eigen::MatrixXd gaussian_expansion(const Points& z, const Points& centres,
                                   const Eigen::MatrixXd& coeffs, double beta, int threads);

}  // namespace vfix::reg
