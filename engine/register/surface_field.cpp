#include "register/surface_field.hpp"

#include "explore/point_grid.hpp"
#include "register/kd_tree.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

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
  const double rho = kWendlandSupportPerWidth * kernel_width;
  inv_rho_ = 1.0 / rho;
  rho2_ = rho * rho;
  if (c_.rows() > 0) {
    lo_ = c_.colwise().minCoeff().transpose() - Vec3::Constant(rho);
    hi_ = c_.colwise().maxCoeff().transpose() + Vec3::Constant(rho);
  }
}

Vec3 SurfaceField::displacement(const Vec3& y) const {
  Vec3 d = Vec3::Zero();
  // Beyond the centres' box grown by the support every kernel is 0: most of
  // an organ's vertices cost one test.
  if ((y.array() < lo_.array()).any() || (y.array() > hi_.array()).any()) return d;
  for (Eigen::Index k = 0; k < c_.rows(); ++k) {
    const double r2 = (y - c_.row(k).transpose()).squaredNorm();
    if (r2 >= rho2_) continue;
    d += wendland_c2(std::sqrt(r2) * inv_rho_) * a_[k] * n_.row(k).transpose();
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
  if (o.max_centres < 0) throw std::invalid_argument("surface field: max_centres must be >= 0");
}

// The field's centres: the model thinned to `spacing`, each with its unit
// normal; the spacing grows (by the square root of the excess, as the
// count of a thinned patch goes with 1 / spacing^2) until at most `cap`
// remain. Returns the spacing used.
double choose_centres(const Points& model, const Points& model_normals, double spacing, int cap, Points& C,
                      Points& Nc) {
  std::vector<Vec3> pts(static_cast<std::size_t>(model.rows()));
  for (Eigen::Index i = 0; i < model.rows(); ++i) pts[static_cast<std::size_t>(i)] = model.row(i).transpose();
  std::vector<uint32_t> keep = explore::thin_points(pts, spacing);
  for (int pass = 0; cap > 0 && keep.size() > static_cast<std::size_t>(cap) && pass < 12; ++pass) {
    spacing *= 1.02 * std::sqrt(static_cast<double>(keep.size()) / cap);
    keep = explore::thin_points(pts, spacing);
  }
  const auto K = static_cast<Eigen::Index>(keep.size());
  C.resize(K, 3);
  Nc.resize(K, 3);
  for (Eigen::Index k = 0; k < K; ++k) {
    C.row(k) = model.row(keep[static_cast<std::size_t>(k)]);
    Nc.row(k) = model_normals.row(keep[static_cast<std::size_t>(k)]).normalized();
  }
  return spacing;
}

struct Weight {
  int32_t k;
  double phi;
};
using Weights = std::vector<std::vector<Weight>>;  // per model point, by ascending k

// phi between each model point and each centre within the support.
Weights kernel_weights(const Points& model, const Points& C, double rho) {
  Weights phi(static_cast<std::size_t>(model.rows()));
  if (C.rows() == 0) return phi;
  const KdTree centres(C);
  std::vector<Neighbour> near;
  for (Eigen::Index i = 0; i < model.rows(); ++i) {
    near.clear();
    centres.radius(Vec3(model.row(i).transpose()), rho * rho, near);
    std::vector<Weight>& w = phi[static_cast<std::size_t>(i)];
    for (const Neighbour& n : near) {
      const double v = wendland_c2(std::sqrt(n.d2) / rho);
      if (v > 0) w.push_back(Weight{n.index, v});
    }
    std::sort(w.begin(), w.end(), [](const Weight& a, const Weight& b) { return a.k < b.k; });
  }
  return phi;
}

// The cost at (R, t, a) and, when asked, its Gauss-Newton normal equations:
// the lower triangle of H, dense as a scatter buffer (U <= 6 + the cap),
// and g.
struct Linearised {
  double cost = 0, sum_r2 = 0;
  std::size_t pairs = 0;
  Eigen::MatrixXd H;  // lower triangle filled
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
        c0_(contacts.colwise().mean().transpose()), moved_(model.rows(), 3),
        count_(static_cast<std::size_t>(model.rows()), 0), rsum_(static_cast<std::size_t>(model.rows()), 0.0) {}

  Eigen::Index amplitudes() const noexcept { return K_; }
  Eigen::Index unknowns() const noexcept { return U_; }
  const Vec3& centroid() const noexcept { return c0_; }
  // The model as the last linearise() moved it.
  const Points& moved() const noexcept { return moved_; }

  Linearised linearise(const Mat3& Rc, const Vec3& tc, const Eigen::VectorXd& ac, bool normal_eq) {
    Linearised L;
    move_model(Rc, tc, ac);
    const KdTree tree(moved_);
    std::fill(count_.begin(), count_.end(), 0);
    std::fill(rsum_.begin(), rsum_.end(), 0.0);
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
      ++count_[j];
      rsum_[j] += r;
    }
    // A contact left without a partner costs as much as one at the
    // threshold: otherwise moving the model away from data would pay.
    const double unpaired = static_cast<double>(contacts_.rows()) - static_cast<double>(L.pairs);
    L.cost = w_data_ * (L.sum_r2 + unpaired * max_d2_) + w_prior_ * ac.squaredNorm();
    if (!normal_eq) return L;

    // The Jacobian of a pair depends only on its model point: the contacts
    // matched to one point add count x J J^T and J x (their residuals' sum).
    L.H = Eigen::MatrixXd::Zero(U_, U_);
    L.g = Eigen::VectorXd::Zero(U_);
    std::vector<double> J;
    std::vector<Eigen::Index> nz;
    for (Eigen::Index jj = 0; jj < model_.rows(); ++jj) {
      const auto j = static_cast<std::size_t>(jj);
      if (count_[j] == 0) continue;
      const Vec3 yj = moved_.row(jj).transpose();
      const Vec3 n = (Rc * normals_.row(jj).transpose()).normalized();
      const Vec3 jr = -(yj - c0_).cross(n);
      J.assign({jr[0], jr[1], jr[2], -n[0], -n[1], -n[2]});
      nz.assign({0, 1, 2, 3, 4, 5});
      for (const Weight& w : phi_[j]) {
        J.push_back(-w.phi * n.dot(Rc * Nc_.row(w.k).transpose()));
        nz.push_back(6 + w.k);
      }
      const double c = w_data_ * count_[j];
      const std::size_t m = nz.size();
      for (std::size_t b = 0; b < m; ++b) {
        L.g[nz[b]] += w_data_ * J[b] * rsum_[j];
        const double cb = c * J[b];
        double* col = L.H.col(nz[b]).data();
        for (std::size_t a = b; a < m; ++a) col[nz[a]] += cb * J[a];  // nz ascends: row >= column
      }
    }
    for (Eigen::Index k = 0; k < K_; ++k) {
      L.H(6 + k, 6 + k) += w_prior_;
      L.g[6 + k] += w_prior_ * ac[k];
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
  std::vector<int> count_;
  std::vector<double> rsum_;
};

// The damped normal equations (H + mu diag H) delta = -g of the full
// problem. Sparse: the amplitudes couple only through a model point both
// kernels reach (two centres within 2 rho), so the pattern is fixed by the
// weights, ordered (AMD) and analysed once, and every LM attempt is one
// numeric LDL^T. With the rigid part held, its rows are replaced by the
// identity and its right-hand side by 0: the same factorisation gives the
// amplitudes' constrained step.
class NormalSolver {
 public:
  NormalSolver(const Weights& phi, Eigen::Index K, bool dense) : U_(6 + K), dense_(dense) {
    if (dense_) return;
    std::vector<uint8_t> mask(static_cast<std::size_t>(K * K), 0);  // (row, col) lower, col-major
    for (const std::vector<Weight>& w : phi)
      for (std::size_t b = 0; b < w.size(); ++b)
        for (std::size_t a = b; a < w.size(); ++a)
          mask[static_cast<std::size_t>(w[b].k) * static_cast<std::size_t>(K) + static_cast<std::size_t>(w[a].k)] = 1;
    std::vector<Eigen::Triplet<double>> trip;
    for (Eigen::Index c = 0; c < 6; ++c)
      for (Eigen::Index r = c; r < U_; ++r) trip.emplace_back(static_cast<int>(r), static_cast<int>(c), 1.0);
    for (Eigen::Index c = 0; c < K; ++c) {
      trip.emplace_back(static_cast<int>(6 + c), static_cast<int>(6 + c), 1.0);  // the prior's diagonal
      for (Eigen::Index r = c + 1; r < K; ++r)
        if (mask[static_cast<std::size_t>(c * K + r)])
          trip.emplace_back(static_cast<int>(6 + r), static_cast<int>(6 + c), 1.0);
    }
    A_.resize(U_, U_);
    A_.setFromTriplets(trip.begin(), trip.end());
    A_.makeCompressed();
    // Each stored value's place in the dense scatter buffer, and the
    // diagonal's place among the values.
    at_.resize(static_cast<std::size_t>(A_.nonZeros()));
    diag_.resize(static_cast<std::size_t>(U_));
    for (Eigen::Index c = 0; c < U_; ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A_, c); it; ++it) {
        const auto v = static_cast<std::size_t>(&it.valueRef() - A_.valuePtr());
        at_[v] = it.row() + c * U_;
        if (it.row() == c) diag_[static_cast<std::size_t>(c)] = v;
      }
    ldlt_.analyzePattern(A_);
  }

  Eigen::Index nonzeros() const noexcept { return dense_ ? U_ * (U_ + 1) / 2 : A_.nonZeros(); }

  // delta over all U unknowns; `rigid` false holds the first 6 at 0.
  // Returns false when the factorisation fails.
  bool solve(const Linearised& L, double mu, bool rigid, Eigen::VectorXd& delta) {
    Eigen::VectorXd rhs = -L.g;
    if (!rigid) rhs.head<6>().setZero();
    if (dense_) {
      Eigen::MatrixXd A = L.H.selfadjointView<Eigen::Lower>();
      for (Eigen::Index p = 0; p < U_; ++p) A(p, p) += mu * (L.H(p, p) + 1e-12);
      if (!rigid) {
        A.topRows<6>().setZero();
        A.leftCols<6>().setZero();
        A.topLeftCorner<6, 6>().setIdentity();
      }
      delta = A.ldlt().solve(rhs);
      return delta.allFinite();
    }
    double* v = A_.valuePtr();
    const double* h = L.H.data();
    for (std::size_t s = 0; s < at_.size(); ++s) v[s] = h[at_[s]];
    for (Eigen::Index p = 0; p < U_; ++p) v[diag_[static_cast<std::size_t>(p)]] += mu * (L.H(p, p) + 1e-12);
    if (!rigid) {
      // Columns 0-5 hold the rigid rows' lower part and the coupling.
      for (Eigen::Index c = 0; c < 6; ++c)
        for (Eigen::SparseMatrix<double>::InnerIterator it(A_, c); it; ++it) it.valueRef() = it.row() == c ? 1 : 0;
    }
    ldlt_.factorize(A_);
    if (ldlt_.info() != Eigen::Success) return false;
    delta = ldlt_.solve(rhs);
    return delta.allFinite();
  }

 private:
  Eigen::Index U_;
  bool dense_;
  Eigen::SparseMatrix<double> A_;  // lower triangle
  std::vector<Eigen::Index> at_;
  std::vector<std::size_t> diag_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
};

// The estimate (R, t, a), with `cur` its linearisation, after the
// Levenberg-Marquardt iterations: a step is taken only if it lowers the
// cost, so a poor start (a rigid estimate a few mm off) cannot run away.
// Two phases: the rigid part alone first (point-to-plane ICP from the
// start's estimate), then rigid and field together. The field's normal
// displacements on a bump's flanks can mimic a small shift of the bump,
// so letting it loose from a start a degree off settles in the valley
// that mixes both; the rigid phase gets the shape's features aligned
// first. Returns the number of steps taken.
int minimise(FieldFit& fit, NormalSolver& solver, const SurfaceFieldOptions& o, Mat3& R, Vec3& t,
             Eigen::VectorXd& a, Linearised& cur) {
  const Eigen::Index U = fit.unknowns(), K = fit.amplitudes();
  const Vec3& c0 = fit.centroid();
  int steps = 0;
  const int first = o.rigid_first && o.fit_rigid ? 0 : 1;
  const int last = K > 0 ? 2 : (o.fit_rigid ? 1 : 0);
  for (int phase = first; phase < last; ++phase) {
    double mu = 1e-4;
    for (int it = 0; it < o.iterations; ++it) {
      bool accepted = false;
      for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(U);
        bool solved = false;
        if (phase == 0) {
          // The rigid part alone: its 6 x 6 block.
          Eigen::Matrix<double, 6, 6> A = cur.H.topLeftCorner<6, 6>().selfadjointView<Eigen::Lower>();
          for (int p = 0; p < 6; ++p) A(p, p) += mu * (cur.H(p, p) + 1e-12);
          delta.head<6>() = A.ldlt().solve(-cur.g.head<6>());
          solved = delta.allFinite();
        } else {
          solved = solver.solve(cur, mu, o.fit_rigid, delta);
        }
        if (!solved) {
          mu *= 10;
          continue;
        }
        const bool rigid = phase == 0 || o.fit_rigid;  // held: R, t stay bit for bit
        const Mat3 dR = rotation_of(delta.segment<3>(0));
        const Mat3 R2 = rigid ? Mat3(dR * R) : R;
        const Vec3 t2 = rigid ? Vec3(dR * (t - c0) + c0 + delta.segment<3>(3)) : t;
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
  Points C(0, 3), Nc(0, 3);
  double spacing = o.centre_spacing;
  if (o.fit_field) spacing = choose_centres(model, model_normals, o.centre_spacing, o.max_centres, C, Nc);
  // The kernel widens with the spacing: the field's smoothness per centre
  // is what the options state.
  const double width = o.kernel_width * spacing / o.centre_spacing;
  const Weights phi = kernel_weights(model, C, kWendlandSupportPerWidth * width);

  FieldFit fit(model, model_normals, contacts, Nc, phi, o);
  NormalSolver solver(phi, fit.amplitudes(), o.dense_reference);
  Mat3 R = R0;
  Vec3 t = t0;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(fit.amplitudes());
  Linearised cur = fit.linearise(R, t, a, true);
  if (cur.pairs < 3)
    throw std::invalid_argument("surface field: fewer than 3 contacts lie within " +
                                std::to_string(o.max_pair_distance * 1e3) + " mm of the model");
  SurfaceFieldResult res;
  res.cost_start = cur.cost;
  res.iterations = minimise(fit, solver, o, R, t, a, cur);
  res.cost = cur.cost;
  res.pairs = cur.pairs;
  res.rms = cur.pairs > 0 ? std::sqrt(cur.sum_r2 / static_cast<double>(cur.pairs)) : 0.0;
  res.max_amplitude = fit.amplitudes() > 0 ? a.cwiseAbs().maxCoeff() : 0.0;
  res.centre_spacing = spacing;
  res.kernel_width = width;
  res.field = SurfaceField(R, t, std::move(C), std::move(Nc), std::move(a), width);
  return res;
}

}  // namespace vfix::reg
