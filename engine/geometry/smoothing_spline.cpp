#include "geometry/smoothing_spline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "geometry/curve_fit_error.hpp"
#include "geometry/curve_parametrisation.hpp"

namespace vfix::geometry {

// ---- evaluation -------------------------------------------------------------

SmoothingSpline::SmoothingSpline(std::vector<double> knots, std::vector<Vec3> values, std::vector<Vec3> second)
    : knots_(std::move(knots)), values_(std::move(values)), second_(std::move(second)) {
  if (knots_.size() < 2 || values_.size() != knots_.size() || second_.size() != knots_.size()) {
    throw std::invalid_argument("SmoothingSpline: needs matching knots, values and second derivatives (at least 2)");
  }
  for (std::size_t i = 1; i < knots_.size(); ++i) {
    if (!(knots_[i] > knots_[i - 1])) throw std::invalid_argument("SmoothingSpline: knots must increase strictly");
  }
}

std::size_t SmoothingSpline::interval(double& t) const noexcept {
  if (std::isnan(t)) t = knots_.front();
  t = std::clamp(t, knots_.front(), knots_.back());
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  const auto i = static_cast<std::size_t>(it - knots_.begin());
  return std::min(i == 0 ? 0 : i - 1, knots_.size() - 2);
}

// The form of Numerical Recipes (3.3): a = (t_(i+1) - t)/h, b = 1 - a,
// g = a g_i + b g_(i+1) + ((a^3 - a) M_i + (b^3 - b) M_(i+1)) h^2 / 6.
Vec3 SmoothingSpline::point(double t) const noexcept {
  const std::size_t i = interval(t);
  const double h = knots_[i + 1] - knots_[i];
  const double a = (knots_[i + 1] - t) / h, b = 1.0 - a;
  return a * values_[i] + b * values_[i + 1] +
         ((a * a * a - a) * second_[i] + (b * b * b - b) * second_[i + 1]) * (h * h / 6.0);
}

Vec3 SmoothingSpline::derivative(double t) const noexcept {
  const std::size_t i = interval(t);
  const double h = knots_[i + 1] - knots_[i];
  const double a = (knots_[i + 1] - t) / h, b = 1.0 - a;
  return (values_[i + 1] - values_[i]) / h +
         (-(3 * a * a - 1) * second_[i] + (3 * b * b - 1) * second_[i + 1]) * (h / 6.0);
}

Vec3 SmoothingSpline::second_derivative(double t) const noexcept {
  const std::size_t i = interval(t);
  const double a = (knots_[i + 1] - t) / (knots_[i + 1] - knots_[i]);
  return a * second_[i] + (1.0 - a) * second_[i + 1];
}

// ---- fitting ----------------------------------------------------------------
//
// Green & Silverman (1994), ch. 2: with h_i = u_(i+1) - u_i, Q (n x n-2) and
// R (n-2 x n-2) tridiagonal, the fitted values and interior second
// derivatives solve (R + a Q'Q) gamma = Q'Y, ghat = Y - a Q gamma. B = R + a
// Q'Q is pentadiagonal and positive definite: an LDL' in O(n), and the band
// of B^-1 (Hutchinson & de Hoog 1985) gives the trace of the hat matrix
// A = I - a Q B^-1 Q' in O(n) too.
//
// The work is done on u = t / L in [0, 1], where B's entries stay near 1
// whatever the curve's size; lambda in t (m^3) is a * L^3.

namespace {

struct Penta {  // symmetric: main diagonal and the first two superdiagonals
  std::vector<double> d0, d1, d2;
  explicit Penta(std::size_t m) : d0(m, 0.0), d1(m, 0.0), d2(m, 0.0) {}
};

class Reinsch {
 public:
  Reinsch(std::span<const Vec3> y, std::vector<double> u) : y_(y), u_(std::move(u)), n_(y.size()), m_(n_ - 2),
        h_(n_ - 1), qtq_(m_), r_(m_), qty_(m_) {
    for (std::size_t i = 0; i + 1 < n_; ++i) h_[i] = u_[i + 1] - u_[i];
    for (std::size_t j = 0; j < m_; ++j) {
      const double a = 1 / h_[j], b = 1 / h_[j + 1];
      qtq_.d0[j] = a * a + (a + b) * (a + b) + b * b;
      if (j + 1 < m_) qtq_.d1[j] = -(a + b) * b - b * (b + 1 / h_[j + 2]);
      if (j + 2 < m_) qtq_.d2[j] = b / h_[j + 2];
      r_.d0[j] = (h_[j] + h_[j + 1]) / 3;
      if (j + 1 < m_) r_.d1[j] = h_[j + 1] / 6;
      qty_[j] = y_[j] * a - y_[j + 1] * (a + b) + y_[j + 2] * b;
    }
  }

  struct Result {
    std::vector<Vec3> ghat, gamma;  // gamma: second derivatives in u at the interior knots
    double rss = 0, dof = 0;
  };

  Result solve(double alpha, bool want_dof) const {
    // LDL' of B = R + alpha Q'Q; L unit lower with subdiagonals l1, l2.
    std::vector<double> d(m_), l1(m_, 0.0), l2(m_, 0.0);
    for (std::size_t j = 0; j < m_; ++j) {
      double dj = r_.d0[j] + alpha * qtq_.d0[j];
      if (j >= 1) dj -= l1[j - 1] * l1[j - 1] * d[j - 1];
      if (j >= 2) dj -= l2[j - 2] * l2[j - 2] * d[j - 2];
      d[j] = dj;
      if (j + 1 < m_) {
        double b1 = r_.d1[j] + alpha * qtq_.d1[j];
        if (j >= 1) b1 -= l2[j - 1] * d[j - 1] * l1[j - 1];
        l1[j] = b1 / dj;
      }
      if (j + 2 < m_) l2[j] = alpha * qtq_.d2[j] / dj;
    }
    Result r;
    r.gamma.assign(m_, Vec3::Zero());
    for (std::size_t j = 0; j < m_; ++j) {
      Vec3 z = qty_[j];
      if (j >= 1) z -= l1[j - 1] * r.gamma[j - 1];
      if (j >= 2) z -= l2[j - 2] * r.gamma[j - 2];
      r.gamma[j] = z;
    }
    for (std::size_t j = 0; j < m_; ++j) r.gamma[j] /= d[j];
    for (std::size_t jj = m_; jj-- > 0;) {
      if (jj + 1 < m_) r.gamma[jj] -= l1[jj] * r.gamma[jj + 1];
      if (jj + 2 < m_) r.gamma[jj] -= l2[jj] * r.gamma[jj + 2];
    }
    // ghat = Y - alpha Q gamma; row i of Q touches columns i-2, i-1, i.
    r.ghat.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      Vec3 qg = Vec3::Zero();
      if (i >= 2) qg += r.gamma[i - 2] / h_[i - 1];
      if (i >= 1 && i - 1 < m_) qg -= r.gamma[i - 1] * (1 / h_[i - 1] + 1 / h_[i]);
      if (i < m_) qg += r.gamma[i] / h_[i];
      r.ghat[i] = y_[i] - alpha * qg;
      r.rss += (y_[i] - r.ghat[i]).squaredNorm();
    }
    if (want_dof) {
      // Band of B^-1, from the bottom up.
      std::vector<double> s0(m_ + 2, 0.0), s1(m_ + 2, 0.0), s2(m_ + 2, 0.0);
      for (std::size_t jj = m_; jj-- > 0;) {
        s2[jj] = -l1[jj] * s1[jj + 1] - l2[jj] * s0[jj + 2];
        s1[jj] = -l1[jj] * s0[jj + 1] - l2[jj] * s1[jj + 1];
        s0[jj] = 1 / d[jj] - l1[jj] * s1[jj] - l2[jj] * s2[jj];
      }
      double tr = 0;  // trace(Q B^-1 Q') = sum over the band of (Q'Q) .* B^-1
      for (std::size_t j = 0; j < m_; ++j) tr += qtq_.d0[j] * s0[j] + 2 * (qtq_.d1[j] * s1[j] + qtq_.d2[j] * s2[j]);
      r.dof = static_cast<double>(n_) - alpha * tr;
    }
    return r;
  }

  double gcv(const Result& r) const {
    const double n = static_cast<double>(n_);
    const double den = 1 - r.dof / n;
    return den > 0 ? (r.rss / n) / (den * den) : std::numeric_limits<double>::infinity();
  }

  // The range of alpha worth searching: from an equivalent kernel narrower
  // than a point spacing to one as wide as the curve, and no farther than B's
  // condition number (about 48 alpha / h^3) allows an accurate solve.
  void search_range(double& lo, double& hi) const {
    const double n = static_cast<double>(n_);
    const double hmin = *std::min_element(h_.begin(), h_.end());
    lo = std::log10(1e-3 / (n * n * n));
    hi = std::min(std::log10(n) + 1, std::log10(1e11 * hmin * hmin * hmin / 48));
    hi = std::max(hi, lo + 1);
  }

  std::size_t n() const { return n_; }

 private:
  std::span<const Vec3> y_;
  std::vector<double> u_;
  std::size_t n_, m_;
  std::vector<double> h_;
  Penta qtq_, r_;
  std::vector<Vec3> qty_;
};

// Golden-section minimum of f over [a, b] in log10(alpha).
template <class F>
double golden(F&& f, double a, double b, double tol) {
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > tol) {
    if (fc < fd) {
      b = d; d = c; fd = fc; c = b - g * (b - a); fc = f(c);
    } else {
      a = c; c = d; fc = fd; d = a + g * (b - a); fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

std::string metres(double v) {
  std::ostringstream s;
  s << v * 1e3 << " mm";
  return s.str();
}

}  // namespace

namespace {

struct Once {
  std::shared_ptr<const SmoothingSpline> spline;
  double lambda = 0, rss = 0, dof = 0, gcv = 0;
};

// One fit at fixed parameters t (strictly increasing, m) of the points y.
Once fit_once(std::span<const Vec3> y, const std::vector<double>& t, const SmoothingRule& rule) {
  const double L = t.back() - t.front();
  std::vector<double> u(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) u[i] = (t[i] - t.front()) / L;
  u.back() = 1.0;
  const Reinsch reinsch(y, std::move(u));
  const double L3 = L * L * L;
  const double n = static_cast<double>(y.size());

  double alpha = 0;
  switch (rule.kind) {
    case SmoothingRule::Kind::lambda:
      alpha = rule.value / L3;
      break;
    case SmoothingRule::Kind::gcv: {
      double lo = 0, hi = 0;
      reinsch.search_range(lo, hi);
      // GCV can have several local minima: a coarse scan finds the basin,
      // golden section refines it.
      constexpr int kGrid = 48;
      const double step = (hi - lo) / kGrid;
      auto score = [&](double l10) { return reinsch.gcv(reinsch.solve(std::pow(10.0, l10), true)); };
      int best = 0;
      double best_score = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= kGrid; ++k) {
        const double sc = score(lo + k * step);
        if (sc < best_score) {
          best_score = sc;
          best = k;
        }
      }
      const double a = lo + std::max(0, best - 1) * step;
      const double b = lo + std::min(kGrid, best + 1) * step;
      alpha = std::pow(10.0, golden(score, a, b, 1e-3));
      break;
    }
    case SmoothingRule::Kind::target_rms: {
      const double target = rule.value;
      double lo = 0, hi = 0;
      reinsch.search_range(lo, hi);
      auto rms = [&](double l10) { return std::sqrt(reinsch.solve(std::pow(10.0, l10), false).rss / n); };
      const double rms_hi = rms(hi);
      if (target > rms_hi) {
        throw std::invalid_argument("fit_smoothing_spline: target RMS " + metres(target) +
                                    " is beyond the smoothest fit this data allows (" + metres(rms_hi) + ")");
      }
      // The residual grows monotonically with lambda: bisect in log lambda.
      double a = lo, b = hi;
      if (rms(a) >= target) {
        b = a;
      } else {
        for (int it = 0; it < 100 && b - a > 1e-6; ++it) {
          const double m = 0.5 * (a + b);
          (rms(m) < target ? a : b) = m;
        }
      }
      alpha = std::pow(10.0, b);
      break;
    }
  }

  const Reinsch::Result r = reinsch.solve(alpha, true);
  std::vector<Vec3> second(y.size(), Vec3::Zero());
  const double to_t = 1 / (L * L);  // d2/dt2 = d2/du2 / L^2
  for (std::size_t j = 0; j + 2 < y.size(); ++j) second[j + 1] = r.gamma[j] * to_t;
  Once once;
  once.spline = std::make_shared<const SmoothingSpline>(t, r.ghat, std::move(second));
  once.lambda = alpha * L3;
  once.rss = r.rss;
  once.dof = r.dof;
  once.gcv = reinsch.gcv(r);
  return once;
}

}  // namespace

SmoothingSplineFit fit_smoothing_spline(std::span<const Vec3> points, const SmoothingRule& rule,
                                        const Parametrisation& parametrisation, const CurveOptions& curve_options) {
  if (points.size() < kSmoothingSplineMinPoints) {
    throw std::invalid_argument("fit_smoothing_spline: needs at least 3 points, found " +
                                std::to_string(points.size()));
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) throw std::invalid_argument("fit_smoothing_spline: point " + std::to_string(i) + " is not finite");
    if (i > 0 && points[i] == points[i - 1]) {
      throw std::invalid_argument("fit_smoothing_spline: points " + std::to_string(i - 1) + " and " +
                                  std::to_string(i) + " coincide (drop consecutive duplicates first)");
    }
  }
  switch (rule.kind) {
    case SmoothingRule::Kind::lambda:
      if (!(rule.value >= 0) || !std::isfinite(rule.value)) {
        throw std::invalid_argument("fit_smoothing_spline: lambda must be finite and >= 0");
      }
      break;
    case SmoothingRule::Kind::target_rms:
      if (!(rule.value > 0) || !std::isfinite(rule.value)) {
        throw std::invalid_argument("fit_smoothing_spline: the target RMS must be positive and finite");
      }
      break;
    case SmoothingRule::Kind::gcv:
      break;
  }

  std::vector<double> t = smoothed_chord_lengths(points, parametrisation_window(points.size(), parametrisation));
  std::vector<std::size_t> order;
  std::vector<Vec3> y(points.size());
  Once once;
  for (int pass = 0;; ++pass) {
    // Knots must increase; the data follow their parameters' order.
    sort_parameters(t, order);
    for (std::size_t i = 0; i < order.size(); ++i) y[i] = points[order[i]];
    once = fit_once(y, t, rule);
    if (pass >= parametrisation.corrections) break;
    t = foot_point_parameters(Curve::from_fit(once.spline, curve_options), points, FootParameter::arc_length);
  }

  SmoothingSplineFit fit;
  fit.spline = once.spline;
  fit.lambda = once.lambda;
  fit.residual_rms = std::sqrt(once.rss / static_cast<double>(points.size()));
  fit.effective_dof = once.dof;
  fit.gcv = once.gcv;
  fit.curve = Curve::from_fit(fit.spline, curve_options);
  const FitError e = measure_fit_error(fit.curve, points);
  fit.rms_error = e.rms;
  fit.max_error = e.max;
  return fit;
}

}  // namespace vfix::geometry
