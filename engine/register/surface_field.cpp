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

void check_inputs(const Points& model, const Points& model_normals, const Points& contacts,
                  const SurfaceFieldOptions& o) {
  if (model.rows() < 3 || contacts.rows() < 3)
    throw std::invalid_argument("surface field: needs at least 3 model points and 3 contacts");
  if (model_normals.rows() != model.rows())
    throw std::invalid_argument("surface field: one normal per model point is needed");
  if (!(o.centre_spacing > 0 && o.kernel_width > 0 && o.sigma_data > 0 && o.amplitude > 0))
    throw std::invalid_argument("surface field: spacing, width, sigma and amplitude must be > 0");
}

// The field's centres: the model thinned to `spacing`, each with its unit
// normal.
void choose_centres(const Points& model, const Points& model_normals, double spacing, Points& C,
                    Points& Nc) {
  std::vector<Vec3> pts(static_cast<std::size_t>(model.rows()));
  for (Eigen::Index i = 0; i < model.rows(); ++i) pts[static_cast<std::size_t>(i)] = model.row(i).transpose();
  const std::vector<uint32_t> keep = explore::thin_points(pts, spacing);
  const auto K = static_cast<Eigen::Index>(keep.size());
  C.resize(K, 3);
  Nc.resize(K, 3);
  for (Eigen::Index k = 0; k < K; ++k) {
    C.row(k) = model.row(keep[static_cast<std::size_t>(k)]);
    Nc.row(k) = model_normals.row(keep[static_cast<std::size_t>(k)]).normalized();
  }
}

struct Weight {
  int32_t k;
  double phi;
};
using Weights = std::vector<std::vector<Weight>>;  // per model point

// phi between each model point and each centre, sparse by the cutoff.
Weights kernel_weights(const Points& model, const Points& C, double inv2s2, double cut2) {
  Weights phi(static_cast<std::size_t>(model.rows()));
  const KdTree centres(C);
  std::vector<Neighbour> near;
  for (Eigen::Index i = 0; i < model.rows(); ++i) {
    near.clear();
    centres.radius(Vec3(model.row(i).transpose()), cut2, near);
    for (const Neighbour& n : near)
      phi[static_cast<std::size_t>(i)].push_back(Weight{n.index, std::exp(-n.d2 * inv2s2)});
  }
  return phi;
}

// The cost at (R, t, a) and, when asked, its Gauss-Newton normal equations.
struct Linearised {
  double cost = 0, sum_r2 = 0;
  std::size_t pairs = 0;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
};

// The fit's problem: the model moved by (R, t, a), matched to the contacts
// anew at each linearisation (ICP style), point to plane, with a Gaussian
// prior on the amplitudes. Unknowns: a rotation vector about the contacts'
// centroid, a translation, then the K amplitudes.
class FieldFit {
 public:
  FieldFit(const Points& model, const Points& model_normals, const Points& contacts,
           const Points& centre_normals, const Weights& phi, const SurfaceFieldOptions& o)
      : model_(model), normals_(model_normals), contacts_(contacts), Nc_(centre_normals),
        phi_(phi), K_(centre_normals.rows()), U_(6 + K_),
        w_data_(1.0 / (o.sigma_data * o.sigma_data)), w_prior_(1.0 / (o.amplitude * o.amplitude)),
        max_d2_(o.max_pair_distance * o.max_pair_distance),
        c0_(contacts.colwise().mean().transpose()), moved_(model.rows(), 3) {}

  Eigen::Index amplitudes() const noexcept { return K_; }
  Eigen::Index unknowns() const noexcept { return U_; }
  const Vec3& centroid() const noexcept { return c0_; }
  // The model as the last linearise() moved it.
  const Points& moved() const noexcept { return moved_; }

  Linearised linearise(const Mat3& Rc, const Vec3& tc, const Eigen::VectorXd& ac, bool normal_eq) {
    Linearised L;
    move_model(Rc, tc, ac);
    const KdTree tree(moved_);
    if (normal_eq) {
      L.H = Eigen::MatrixXd::Zero(U_, U_);
      L.g = Eigen::VectorXd::Zero(U_);
    }
    Eigen::VectorXd J = Eigen::VectorXd::Zero(U_);
    std::vector<Eigen::Index> nz;
    for (Eigen::Index i = 0; i < contacts_.rows(); ++i) {
      const Vec3 x = contacts_.row(i).transpose();
      const Neighbour nb = tree.nearest(x);
      if (nb.d2 > max_d2_) continue;
      const auto j = static_cast<std::size_t>(nb.index);
      const Vec3 yj = moved_.row(nb.index).transpose();
      // The moved point's normal: the rotated normal (the field tilts it a
      // little, a second-order effect on a point-to-plane step).
      const Vec3 n = (Rc * normals_.row(nb.index).transpose()).normalized();
      const double r = n.dot(x - yj);
      L.sum_r2 += r * r;
      ++L.pairs;
      if (!normal_eq) continue;
      nz.assign({0, 1, 2, 3, 4, 5});
      J.segment<3>(0) = -(yj - c0_).cross(n);
      J.segment<3>(3) = -n;
      for (const Weight& w : phi_[j]) {
        J[6 + w.k] = -w.phi * n.dot(Rc * Nc_.row(w.k).transpose());
        nz.push_back(6 + w.k);
      }
      for (Eigen::Index p : nz) {
        L.g[p] += w_data_ * J[p] * r;
        for (Eigen::Index q : nz) L.H(p, q) += w_data_ * J[p] * J[q];
      }
      for (const Weight& w : phi_[j]) J[6 + w.k] = 0;
    }
    // A contact left without a partner costs as much as one at the
    // threshold: otherwise moving the model away from data would pay.
    const double unpaired = static_cast<double>(contacts_.rows()) - static_cast<double>(L.pairs);
    L.cost = w_data_ * (L.sum_r2 + unpaired * max_d2_) + w_prior_ * ac.squaredNorm();
    if (normal_eq) {
      for (Eigen::Index k = 0; k < K_; ++k) {
        L.H(6 + k, 6 + k) += w_prior_;
        L.g[6 + k] += w_prior_ * ac[k];
      }
    }
    return L;
  }

 private:
  void move_model(const Mat3& Rc, const Vec3& tc, const Eigen::VectorXd& ac) {
    for (Eigen::Index i = 0; i < model_.rows(); ++i) {
      Vec3 d = Vec3::Zero();
      for (const Weight& w : phi_[static_cast<std::size_t>(i)])
        d += w.phi * ac[w.k] * Nc_.row(w.k).transpose();
      moved_.row(i) = (Rc * (Vec3(model_.row(i).transpose()) + d) + tc).transpose();
    }
  }

  const Points &model_, &normals_, &contacts_, &Nc_;
  const Weights& phi_;
  Eigen::Index K_, U_;
  double w_data_, w_prior_, max_d2_;
  Vec3 c0_;
  Points moved_;
};

// The estimate (R, t, a), with `cur` its linearisation, after the
// Levenberg-Marquardt iterations: a step is taken only if it lowers the
// cost, so a poor start (a rigid estimate a few mm off) cannot run away.
// Two phases: the rigid part alone first (point-to-plane ICP from CPD's
// estimate), then rigid and field together. The field's normal
// displacements on a bump's flanks can mimic a small shift of the bump,
// so letting it loose from a start a degree off settles in the valley
// that mixes both; the rigid phase gets the shape's features aligned
// first. Returns the number of steps taken.
int minimise(FieldFit& fit, const SurfaceFieldOptions& o, Mat3& R, Vec3& t, Eigen::VectorXd& a,
             Linearised& cur) {
  const Eigen::Index U = fit.unknowns(), K = fit.amplitudes();
  const Vec3& c0 = fit.centroid();
  int steps = 0;
  for (int phase = o.rigid_first ? 0 : 1; phase < 2; ++phase) {
    const Eigen::Index free = phase == 0 ? 6 : U;
    double mu = 1e-4;
    for (int it = 0; it < o.iterations; ++it) {
      bool accepted = false;
      for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
        Eigen::MatrixXd A = cur.H.topLeftCorner(free, free);
        for (Eigen::Index p = 0; p < free; ++p) A(p, p) += mu * (cur.H(p, p) + 1e-12);
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(U);
        delta.head(free) = A.ldlt().solve(-cur.g.head(free));
        if (!delta.allFinite()) {
          mu *= 10;
          continue;
        }
        const Mat3 dR = rotation_of(delta.segment<3>(0));
        const Mat3 R2 = dR * R;
        const Vec3 t2 = dR * (t - c0) + c0 + delta.segment<3>(3);
        const Eigen::VectorXd a2 = a + delta.tail(K);
        Linearised next = fit.linearise(R2, t2, a2, false);
        if (next.cost < cur.cost) {
          accepted = true;
          const Points& moved = fit.moved();  // by the step just tried
          const double extent = (moved.rowwise() - c0.transpose()).rowwise().norm().maxCoeff();
          const double step = delta.segment<3>(0).norm() * extent + delta.segment<3>(3).norm() +
                              (K > 0 ? delta.tail(K).cwiseAbs().maxCoeff() : 0.0);
          R = R2;
          t = t2;
          a = a2;
          mu = std::max(mu / 3, 1e-9);
          cur = fit.linearise(R, t, a, true);
          ++steps;
          if (step < o.tolerance) it = o.iterations;  // converged
        } else {
          mu *= 4;
        }
      }
      if (!accepted) break;  // no step lowers the cost: a minimum
    }
  }
  return steps;
}

}  // namespace

SurfaceFieldResult fit_surface_field(const Points& model, const Points& model_normals,
                                     const Points& contacts, const Mat3& R0, const Vec3& t0,
                                     const SurfaceFieldOptions& o) {
  check_inputs(model, model_normals, contacts, o);
  Points C, Nc;
  choose_centres(model, model_normals, o.centre_spacing, C, Nc);
  const double inv2s2 = 1.0 / (2 * o.kernel_width * o.kernel_width);
  const double cut2 = std::log(1e12) / inv2s2;
  const Weights phi = kernel_weights(model, C, inv2s2, cut2);

  FieldFit fit(model, model_normals, contacts, Nc, phi, o);
  Mat3 R = R0;
  Vec3 t = t0;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(fit.amplitudes());
  Linearised cur = fit.linearise(R, t, a, true);
  if (cur.pairs < 3)
    throw std::invalid_argument("surface field: fewer than 3 contacts lie within " +
                                std::to_string(o.max_pair_distance * 1e3) + " mm of the model");
  SurfaceFieldResult res;
  res.iterations = minimise(fit, o, R, t, a, cur);
  res.pairs = cur.pairs;
  res.rms = cur.pairs > 0 ? std::sqrt(cur.sum_r2 / static_cast<double>(cur.pairs)) : 0.0;
  res.max_amplitude = fit.amplitudes() > 0 ? a.cwiseAbs().maxCoeff() : 0.0;
  res.field = SurfaceField(R, t, std::move(C), std::move(Nc), std::move(a), o.kernel_width);
  return res;
}

}  // namespace vfix::reg
