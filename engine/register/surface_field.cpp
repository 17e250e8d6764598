#include "register/surface_field.hpp"

#include "explore/point_grid.hpp"
#include "register/kd_tree.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vfix::reg {

SurfaceField::SurfaceField(const Mat3& R, const Vec3& t, Points centres, Points normals,
                           Eigen::VectorXd amplitudes, double kernel_width)
    : R_(R), t_(t), c_(std::move(centres)), n_(std::move(normals)), a_(std::move(amplitudes)) {
  if (c_.rows() != n_.rows() || c_.rows() != a_.size())
    throw std::invalid_argument("surface field: centres, normals and amplitudes differ in count");
  if (!(kernel_width > 0)) throw std::invalid_argument("surface field: kernel width must be > 0");
  inv2s2_ = 1.0 / (2 * kernel_width * kernel_width);
  cutoff2_ = std::log(1e12) / inv2s2_;
}

Vec3 SurfaceField::displacement(const Vec3& y) const {
  Vec3 d = Vec3::Zero();
  for (Eigen::Index k = 0; k < c_.rows(); ++k) {
    const double r2 = (y - c_.row(k).transpose()).squaredNorm();
    if (r2 > cutoff2_) continue;
    d += std::exp(-r2 * inv2s2_) * a_[k] * n_.row(k).transpose();
  }
  return d;
}

Vec3 SurfaceField::apply(const Vec3& y) const { return R_ * (y + displacement(y)) + t_; }

Points SurfaceField::apply(const Points& y) const {
  Points out(y.rows(), 3);
  for (Eigen::Index i = 0; i < y.rows(); ++i) out.row(i) = apply(Vec3(y.row(i).transpose())).transpose();
  return out;
}

namespace {

Mat3 rotation_of(const Vec3& w) {
  const double a = w.norm();
  if (a < 1e-15) return Mat3::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

}  // namespace

SurfaceFieldResult fit_surface_field(const Points& model, const Points& model_normals,
                                     const Points& contacts, const Mat3& R0, const Vec3& t0,
                                     const SurfaceFieldOptions& o) {
  if (model.rows() < 3 || contacts.rows() < 3)
    throw std::invalid_argument("surface field: needs at least 3 model points and 3 contacts");
  if (model_normals.rows() != model.rows())
    throw std::invalid_argument("surface field: one normal per model point is needed");
  if (!(o.centre_spacing > 0 && o.kernel_width > 0 && o.sigma_data > 0 && o.amplitude > 0))
    throw std::invalid_argument("surface field: spacing, width, sigma and amplitude must be > 0");

  // Centres: the model thinned.
  std::vector<Vec3> pts(static_cast<std::size_t>(model.rows()));
  for (Eigen::Index i = 0; i < model.rows(); ++i) pts[static_cast<std::size_t>(i)] = model.row(i).transpose();
  const std::vector<uint32_t> keep = explore::thin_points(pts, o.centre_spacing);
  const auto K = static_cast<Eigen::Index>(keep.size());
  Points C(K, 3), Nc(K, 3);
  for (Eigen::Index k = 0; k < K; ++k) {
    C.row(k) = model.row(keep[static_cast<std::size_t>(k)]);
    Nc.row(k) = model_normals.row(keep[static_cast<std::size_t>(k)]).normalized();
  }
  // phi between each model point and each centre, sparse by the cutoff.
  const double inv2s2 = 1.0 / (2 * o.kernel_width * o.kernel_width);
  const double cut2 = std::log(1e12) / inv2s2;
  struct Weight {
    int32_t k;
    double phi;
  };
  std::vector<std::vector<Weight>> phi(static_cast<std::size_t>(model.rows()));
  {
    const KdTree centres(C);
    std::vector<Neighbour> near;
    for (Eigen::Index i = 0; i < model.rows(); ++i) {
      near.clear();
      centres.radius(Vec3(model.row(i).transpose()), cut2, near);
      for (const Neighbour& n : near)
        phi[static_cast<std::size_t>(i)].push_back(Weight{n.index, std::exp(-n.d2 * inv2s2)});
    }
  }

  Mat3 R = R0;
  Vec3 t = t0;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(K);
  const Eigen::Index U = 6 + K;
  const double w_data = 1.0 / (o.sigma_data * o.sigma_data);
  const double w_prior = 1.0 / (o.amplitude * o.amplitude);
  const double max_d2 = o.max_pair_distance * o.max_pair_distance;
  Vec3 c0 = contacts.colwise().mean().transpose();

  SurfaceFieldResult res;
  Points moved(model.rows(), 3);
  auto deform = [&] {
    for (Eigen::Index i = 0; i < model.rows(); ++i) {
      Vec3 d = Vec3::Zero();
      for (const Weight& w : phi[static_cast<std::size_t>(i)])
        d += w.phi * a[w.k] * Nc.row(w.k).transpose();
      moved.row(i) = (R * (Vec3(model.row(i).transpose()) + d) + t).transpose();
    }
  };
  for (int it = 0; it < o.iterations; ++it) {
    deform();
    const KdTree tree(moved);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(U, U);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(U);
    Eigen::VectorXd J(U);
    double sum_r2 = 0;
    std::size_t pairs = 0;
    for (Eigen::Index i = 0; i < contacts.rows(); ++i) {
      const Vec3 x = contacts.row(i).transpose();
      const Neighbour nb = tree.nearest(x);
      if (nb.d2 > max_d2) continue;
      const auto j = static_cast<std::size_t>(nb.index);
      const Vec3 yj = moved.row(nb.index).transpose();
      // The normal of the moved model point: the rotated normal (the field
      // tilts it a little, a second-order effect on a point-to-plane step).
      const Vec3 n = (R * model_normals.row(nb.index).transpose()).normalized();
      const double r = n.dot(x - yj);
      J.setZero();
      J.segment<3>(0) = -(yj - c0).cross(n);
      J.segment<3>(3) = -n;
      for (const Weight& w : phi[j]) J[6 + w.k] = -w.phi * n.dot(R * Nc.row(w.k).transpose());
      // Sparse in the field part: accumulate only the non-zero columns.
      std::vector<Eigen::Index> nz{0, 1, 2, 3, 4, 5};
      for (const Weight& w : phi[j]) nz.push_back(6 + w.k);
      for (Eigen::Index p : nz) {
        g[p] += w_data * J[p] * r;
        for (Eigen::Index q : nz) H(p, q) += w_data * J[p] * J[q];
      }
      sum_r2 += r * r;
      ++pairs;
    }
    if (pairs < 3) throw std::invalid_argument("surface field: fewer than 3 contacts lie within " +
                                               std::to_string(o.max_pair_distance * 1e3) +
                                               " mm of the model");
    // The prior on the field's amplitudes; a whisper of damping on the
    // rigid part keeps a flat patch (rotation about its normal barely
    // observed) from drifting.
    for (Eigen::Index k = 0; k < K; ++k) {
      H(6 + k, 6 + k) += w_prior;
      g[6 + k] += w_prior * a[k];
    }
    for (Eigen::Index p = 0; p < 6; ++p) H(p, p) += 1e-9 * (H(p, p) + 1.0);
    const Eigen::VectorXd delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) break;
    const Mat3 dR = rotation_of(delta.segment<3>(0));
    R = dR * R;
    t = dR * (t - c0) + c0 + delta.segment<3>(3);
    a += delta.tail(K);
    res.iterations = it + 1;
    res.pairs = pairs;
    res.rms = std::sqrt(sum_r2 / static_cast<double>(pairs));
    // Largest motion of a model point this step, bounded above by the
    // rotation at the patch's extent plus the translation and field steps.
    const double extent = (moved.rowwise() - c0.transpose()).rowwise().norm().maxCoeff();
    const double step = delta.segment<3>(0).norm() * extent + delta.segment<3>(3).norm() +
                        (K > 0 ? delta.tail(K).cwiseAbs().maxCoeff() : 0.0);
    if (step < o.tolerance) break;
  }
  res.max_amplitude = K > 0 ? a.cwiseAbs().maxCoeff() : 0.0;
  res.field = SurfaceField(R, t, std::move(C), std::move(Nc), std::move(a), o.kernel_width);
  return res;
}

}  // namespace vfix::reg
