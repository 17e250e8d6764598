#include "render/algorithm1.hpp"

#include <vfix/frames.hpp>

#include <cmath>

namespace vfix::render {

namespace {

bool all_finite(const double* a, int n) noexcept {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(a[i])) return false;
  return true;
}

// Every field, including the gains of the half not selected this tick: a
// NaN there is a broken fixture, and the next tick would select it.
bool element_finite(const vfix_vf_element& el) noexcept {
  return all_finite(el.R_WC, 9) && all_finite(el.p_WC, 3) && all_finite(el.k_pos, 3) &&
         all_finite(el.k_neg, 3) && all_finite(el.b_pos, 3) && all_finite(el.b_neg, 3) &&
         all_finite(el.a_pos, 3) && all_finite(el.a_neg, 3) && all_finite(el.deadband_pos, 3) &&
         all_finite(el.deadband_neg, 3);
}

// False, leaving f_T_W untouched, when the element must be dropped.
bool try_element_force(const vfix_vf_element& el, const Eigen::Vector3d& p_WT,
                       const Eigen::Vector3d& v_WT_W, Eigen::Vector3d& f_T_W_out) noexcept {
  if (!p_WT.allFinite() || !v_WT_W.allFinite() || !element_finite(el)) return false;
  const auto R_WC = as_mat3(el.R_WC);
  // The paper prints e = Rc (p - pc) but means the position of the tool in
  // C, F_c^-1 p = Rc^T (p - pc); sawControllers' osaCartesianImpedanceController
  // computes the same, R_F^T (p - ForcePosition). With Rc itself the error
  // of a rotated frame would be rotated the wrong way.
  const Eigen::Vector3d e_C = R_WC.transpose() * (p_WT - as_vec3(el.p_WC));
  const Eigen::Vector3d v_C = R_WC.transpose() * v_WT_W;

  Eigen::Vector3d g_C;
  for (int i = 0; i < 3; ++i) {
    double e = e_C[i];
    // Algorithm 1 line 5 takes the negative half at e_i <= 0 (the dVRK uses
    // < 0; the two differ only on the boundary, where e = 0 makes the
    // spring term vanish anyway and only bias and damping differ).
    // Deadbands use |db| as the dVRK does, so a sign slip cannot turn a
    // deadband into a pre-load.
    if (e > 0.0) {
      e = std::fmax(e - std::fabs(el.deadband_pos[i]), 0.0);
      g_C[i] = el.a_pos[i] - el.k_pos[i] * e - el.b_pos[i] * v_C[i];
    } else {
      e = std::fmin(e + std::fabs(el.deadband_neg[i]), 0.0);
      g_C[i] = el.a_neg[i] - el.k_neg[i] * e - el.b_neg[i] * v_C[i];
    }
  }
  const Eigen::Vector3d f_T_W = R_WC * g_C;
  // Finite inputs can still overflow (huge gain times huge error).
  if (!f_T_W.allFinite()) return false;
  f_T_W_out = f_T_W;
  return true;
}

}  // namespace

Eigen::Vector3d element_force(const vfix_vf_element& el, const Eigen::Vector3d& p_WT,
                              const Eigen::Vector3d& v_WT_W) noexcept {
  Eigen::Vector3d f_T_W = Eigen::Vector3d::Zero();
  if (!try_element_force(el, p_WT, v_WT_W, f_T_W)) return Eigen::Vector3d::Zero();
  return f_T_W;
}

RenderResult render(std::span<const vfix_vf_element> elements, const Eigen::Vector3d& p_WT,
                    const Eigen::Vector3d& v_WT_W, double max_force) noexcept {
  RenderResult r{Eigen::Vector3d::Zero(), 0.0, false, 0};
  if (!p_WT.allFinite() || !v_WT_W.allFinite()) {
    r.rejected = static_cast<uint32_t>(elements.size());
    return r;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const vfix_vf_element& el : elements) {
    Eigen::Vector3d f;
    if (try_element_force(el, p_WT, v_WT_W, f)) {
      sum += f;
    } else {
      ++r.rejected;
    }
  }
  if (!sum.allFinite()) {  // finite terms whose sum overflows
    r.rejected = static_cast<uint32_t>(elements.size());
    return r;
  }
  // hypot does not overflow where x^2 + y^2 + z^2 would.
  const double norm = std::hypot(sum.x(), sum.y(), sum.z());
  r.unsaturated_norm = norm;
  const double limit = (std::isfinite(max_force) && max_force > 0.0) ? max_force : 0.0;
  if (norm > limit) {
    r.saturated = true;
    r.f_T_W = (limit > 0.0) ? Eigen::Vector3d(sum * (limit / norm)) : Eigen::Vector3d::Zero();
  } else {
    r.f_T_W = sum;
  }
  return r;
}

}  // namespace vfix::render
