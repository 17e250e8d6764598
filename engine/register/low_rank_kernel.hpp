// The Nystrom approximation of the non-rigid kernel matrix G (M x M,
// G_ij = exp(-|y_i - y_j|^2 / (2 beta^2))) on k landmarks L of Y:
//   G ~ G_YL G_LL^+ G_LY = Phi Phi^T,  Phi = G_YL U S^(-1/2)   (M x r)
// with G_LL = U S U^T, eigenvalues below 1e-12 of the largest dropped (r <= k).
// Since Phi Phi^T W = G_YL (U S^(-1/2) Phi^T W), the displacement G W is a
// kernel expansion on the k landmarks alone, which is what the transform
// keeps: applying it to the model's 100k vertices costs 100k k kernels.
// Threads: [modeler].
#pragma once

#include <Eigen/Core>
#include <vector>

#include "register/cpd_transform.hpp"

namespace vfix::reg {

struct LowRankKernel {
  Points landmarks;           // k x 3
  Eigen::MatrixXd phi;        // M x r
  Eigen::MatrixXd to_coeff;   // k x r: landmark coefficients = to_coeff * (Phi^T W)
  int rank() const noexcept { return static_cast<int>(phi.cols()); }
};

// k points of Y spread by farthest-point sampling, from the one nearest the
// centroid: deterministic, and it covers the set's extremities, where a
// random sample leaves the kernel least well approximated.
std::vector<int> farthest_point_sample(const Points& Y, int k);

LowRankKernel nystrom_kernel(const Points& Y, double beta, int k, int threads);

}  // namespace vfix::reg
