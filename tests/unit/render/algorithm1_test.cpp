// Algorithm 1, branch by branch, against forces worked out by hand.
#include "render/algorithm1.hpp"

#include <vfix/frames.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

namespace {

using Eigen::Vector3d;
using vfix::Mat3;
using vfix::render::element_force;
using vfix::render::render;
using vfix::render::RenderResult;

constexpr double kTol = 1e-12;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Frame C = [R_WC, p_WC], every gain zero.
vfix_vf_element element(const Mat3& R_WC = Mat3::Identity(),
                        const Vector3d& p_WC = Vector3d::Zero()) {
  vfix_vf_element e{};
  vfix::store(R_WC, e.R_WC);
  vfix::store(p_WC, e.p_WC);
  return e;
}

void expect_near(const Vector3d& actual, const Vector3d& expected, double tol = kTol) {
  EXPECT_NEAR(actual.x(), expected.x(), tol) << "actual " << actual.transpose();
  EXPECT_NEAR(actual.y(), expected.y(), tol) << "actual " << actual.transpose();
  EXPECT_NEAR(actual.z(), expected.z(), tol) << "actual " << actual.transpose();
}

const Vector3d kRest = Vector3d::Zero();

// ---------------------------------------------------------------------------
// Half selection by the sign of e
// ---------------------------------------------------------------------------

TEST(Algorithm1, PositiveErrorUsesPositiveStiffnessAndPullsBack) {
  vfix_vf_element el = element();
  el.k_pos[2] = 100.0;  // N/m
  el.k_neg[2] = 999.0;  // must not be used
  // 1 cm above the frame: g_z = -100 * 0.01 = -1 N.
  expect_near(element_force(el, Vector3d(0, 0, 0.01), kRest), Vector3d(0, 0, -1.0));
}

TEST(Algorithm1, NegativeErrorUsesNegativeStiffnessAndPushesOut) {
  vfix_vf_element el = element();
  el.k_pos[2] = 999.0;
  el.k_neg[2] = 200.0;
  // 2 cm below: g_z = -200 * (-0.02) = +4 N.
  expect_near(element_force(el, Vector3d(0, 0, -0.02), kRest), Vector3d(0, 0, 4.0));
}

TEST(Algorithm1, ZeroErrorSelectsTheNegativeHalfAsThePaper) {
  vfix_vf_element el = element();
  el.a_pos[0] = 1.0;
  el.a_neg[0] = -2.0;
  el.b_pos[0] = 7.0;
  el.b_neg[0] = 3.0;
  // e_x == 0 exactly: Algorithm 1 line 5 (e_i <= 0) -> a- and b-.
  // g_x = -2 - 3 * 0.1 = -2.3 N.
  expect_near(element_force(el, Vector3d::Zero(), Vector3d(0.1, 0, 0)), Vector3d(-2.3, 0, 0));
}

TEST(Algorithm1, AxesSelectTheirHalvesIndependently) {
  vfix_vf_element el = element();
  for (int i = 0; i < 3; ++i) {
    el.k_pos[i] = 10.0 * (i + 1);
    el.k_neg[i] = 1000.0 * (i + 1);
  }
  // e = (+0.1, -0.1, +0.2): g = (-10*0.1, -2000*(-0.1), -30*0.2) = (-1, 200, -6).
  expect_near(element_force(el, Vector3d(0.1, -0.1, 0.2), kRest), Vector3d(-1, 200, -6));
}

// ---------------------------------------------------------------------------
// Deadbands
// ---------------------------------------------------------------------------

TEST(Algorithm1, PositiveDeadbandRemovesTheSpringInsideAndShiftsItOutside) {
  vfix_vf_element el = element();
  el.k_pos[2] = 100.0;
  el.deadband_pos[2] = 0.005;
  el.deadband_neg[2] = 0.5;  // the other side's band must not matter here
  expect_near(element_force(el, Vector3d(0, 0, 0.003), kRest), Vector3d::Zero());
  // 8 mm, 5 mm of band: g = -100 * 0.003 = -0.3 N.
  expect_near(element_force(el, Vector3d(0, 0, 0.008), kRest), Vector3d(0, 0, -0.3));
}

TEST(Algorithm1, NegativeDeadbandRemovesTheSpringInsideAndShiftsItOutside) {
  vfix_vf_element el = element();
  el.k_neg[1] = 500.0;
  el.deadband_neg[1] = 0.004;
  el.deadband_pos[1] = 0.5;
  expect_near(element_force(el, Vector3d(0, -0.002, 0), kRest), Vector3d::Zero());
  // -10 mm, 4 mm of band: g = -500 * (-0.006) = +3 N.
  expect_near(element_force(el, Vector3d(0, -0.010, 0), kRest), Vector3d(0, 3.0, 0));
}

TEST(Algorithm1, DeadbandKeepsBiasAndDamping) {
  vfix_vf_element el = element();
  el.k_pos[2] = 100.0;
  el.b_pos[2] = 2.0;
  el.a_pos[2] = 0.5;
  el.deadband_pos[2] = 0.01;
  // Inside the band only the spring goes: g = 0.5 - 2 * 0.05 = 0.4 N.
  expect_near(element_force(el, Vector3d(0, 0, 0.002), Vector3d(0, 0, 0.05)),
              Vector3d(0, 0, 0.4));
}

TEST(Algorithm1, NegativeDeadbandValueActsLikeItsMagnitudeAsTheDvrk) {
  vfix_vf_element el = element();
  el.k_pos[2] = 100.0;
  el.deadband_pos[2] = -0.005;
  expect_near(element_force(el, Vector3d(0, 0, 0.008), kRest), Vector3d(0, 0, -0.3));
}

// ---------------------------------------------------------------------------
// Damping and bias
// ---------------------------------------------------------------------------

TEST(Algorithm1, DampingOpposesVelocityWithTheHalfChosenByPosition) {
  vfix_vf_element el = element();
  el.b_pos[2] = 4.0;
  el.b_neg[2] = 40.0;
  // Above the frame (e > 0) and moving down: the positive half's damper,
  // g = -4 * (-0.25) = +1 N, although the velocity is negative.
  expect_near(element_force(el, Vector3d(0, 0, 0.01), Vector3d(0, 0, -0.25)),
              Vector3d(0, 0, 1.0));
  // Below (e < 0), same velocity: g = -40 * (-0.25) = +10 N.
  expect_near(element_force(el, Vector3d(0, 0, -0.01), Vector3d(0, 0, -0.25)),
              Vector3d(0, 0, 10.0));
}

TEST(Algorithm1, NegativeHalfDampingOpposesMotionOutwardToo) {
  vfix_vf_element el = element();
  el.k_neg[2] = 1000.0;
  el.b_neg[2] = 5.0;
  // 2 mm inside and rising at 10 cm/s: the damper still takes the negative
  // half (position decides) and opposes the motion:
  // g = -1000 * (-0.002) - 5 * 0.1 = 2 - 0.5 = 1.5 N.
  expect_near(element_force(el, Vector3d(0, 0, -0.002), Vector3d(0, 0, 0.1)),
              Vector3d(0, 0, 1.5), 1e-12);
}

TEST(Algorithm1, BiasOnBothHalvesIsContinuousThroughZero) {
  // The surface-following element: a+ = a- = -0.7 N, k- = 1000 N/m.
  vfix_vf_element el = element();
  el.a_pos[2] = el.a_neg[2] = -0.7;
  el.k_neg[2] = 1000.0;
  expect_near(element_force(el, Vector3d(0, 0, 1e-9), kRest), Vector3d(0, 0, -0.7), 1e-12);
  expect_near(element_force(el, Vector3d(0, 0, 0.0), kRest), Vector3d(0, 0, -0.7), 1e-12);
  // 2 mm in: -0.7 + 2 = 1.3 N out; at rest 0.7 mm in, nothing.
  expect_near(element_force(el, Vector3d(0, 0, -0.002), kRest), Vector3d(0, 0, 1.3), 1e-12);
  expect_near(element_force(el, Vector3d(0, 0, -0.0007), kRest), Vector3d::Zero(), 1e-12);
}

TEST(Algorithm1, BiasIsAddedPerHalf) {
  vfix_vf_element el = element();
  el.a_pos[2] = -0.7;  // surface following: hold contact from above
  el.a_neg[2] = 0.0;
  el.k_neg[2] = 800.0;
  expect_near(element_force(el, Vector3d(0, 0, 0.02), kRest), Vector3d(0, 0, -0.7));
  // Below: g = 0 - 800 * (-0.001) = 0.8 N.
  expect_near(element_force(el, Vector3d(0, 0, -0.001), kRest), Vector3d(0, 0, 0.8));
}

TEST(Algorithm1, AllTermsOfOneHalfAddUp) {
  vfix_vf_element el = element();
  el.k_neg[0] = 300.0;
  el.b_neg[0] = 5.0;
  el.a_neg[0] = 0.25;
  el.deadband_neg[0] = 0.001;
  // e = -0.011 -> -0.010 after the band, v = 0.2:
  // g = 0.25 + 300 * 0.010 - 5 * 0.2 = 2.25 N.
  expect_near(element_force(el, Vector3d(-0.011, 0, 0), Vector3d(0.2, 0, 0)),
              Vector3d(2.25, 0, 0), 1e-9);
}

// ---------------------------------------------------------------------------
// Frames
// ---------------------------------------------------------------------------

TEST(Algorithm1, TranslatedFrameMeasuresFromItsOrigin) {
  vfix_vf_element el = element(Mat3::Identity(), Vector3d(0.1, 0.2, 0.3));
  el.k_neg[2] = 100.0;
  expect_near(element_force(el, Vector3d(0.5, -0.4, 0.29), kRest), Vector3d(0, 0, 1.0), 1e-9);
}

TEST(Algorithm1, RotatedFrameUsesTheTransposeOfRc) {
  // C rotated +90 deg about W's z: x_C = y_W, y_C = -x_W.
  const Mat3 R_WC = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  vfix_vf_element el = element(R_WC, Vector3d(1, 2, 3));
  el.k_neg[1] = 100.0;  // only y_C, only its negative half
  // Tool 1 cm along +x_W from p_WC: e = R^T d = (0, -0.01, 0), so y_C's
  // negative half: g_y = +1 N, f = R g = 1 N along y_C = -x_W, back to p_WC.
  // With Rc instead of Rc^T (the paper's typo) e_y would be +0.01, the
  // positive half (zero gains) and no force.
  expect_near(element_force(el, Vector3d(1.01, 2, 3), kRest), Vector3d(-1.0, 0, 0), 1e-9);
}

TEST(Algorithm1, RotatedFrameExpressesTheForceInW) {
  // +90 deg about x: z_C = -y_W.
  const Mat3 R_WC = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  vfix_vf_element el = element(R_WC, Vector3d(1, 2, 3));
  el.k_pos[2] = 100.0;
  el.b_pos[2] = 10.0;
  // d = (0, -0.01, 0) -> e_z = +0.01; v_W = (0, -0.02, 0) -> v_z = +0.02.
  // g_z = -1 - 0.2 = -1.2 N along z_C = -y_W: f = (0, 1.2, 0).
  expect_near(element_force(el, Vector3d(1, 1.99, 3), Vector3d(0, -0.02, 0)),
              Vector3d(0, 1.2, 0), 1e-9);
}

TEST(Algorithm1, RotatedFrameSelectsHalvesAndDeadbandsInItsOwnAxes) {
  // +90 deg about z: x_C = y_W, y_C = -x_W, z_C = z_W.
  const Mat3 R_WC = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  vfix_vf_element el = element(R_WC, Vector3d(0, 0, 0));
  el.k_pos[0] = 100.0;  // x_C, positive half
  el.k_neg[0] = 900.0;
  el.k_pos[1] = 800.0;
  el.k_neg[1] = 200.0;  // y_C, negative half
  el.deadband_pos[0] = 0.002;
  el.deadband_neg[1] = 0.001;
  // d_W = (0.004, 0.005, 0): e_C = R^T d = (0.005, -0.004, 0).
  // x_C: 0.005 - 0.002 = 0.003 -> g_x = -100 * 0.003 = -0.3 N (along +y_W: -0.3 y_W)
  // y_C: -0.004 + 0.001 = -0.003 -> g_y = -200 * (-0.003) = +0.6 N (along -x_W)
  // f_W = R g = g_x x_C + g_y y_C = (-0.6, -0.3, 0).
  expect_near(element_force(el, Vector3d(0.004, 0.005, 0), kRest), Vector3d(-0.6, -0.3, 0), 1e-12);
}

TEST(Algorithm1, MatchesTheDvrkControllerWithNegatedGains) {
  // sawControllers' osaCartesianImpedanceController, per axis:
  //   e = R^T (p - ForcePosition), v = R^T v; e > 0: e = max(e - |DB+|, 0),
  //   F = P+ e + D+ v + Bias+; else e = min(e + |DB-|, 0), F = P- e + D- v + Bias-;
  //   F_W = R F. With P = -k, D = -b, Bias = a it is Algorithm 1.
  const Mat3 R = Eigen::AngleAxisd(1.1, Vector3d(-1, 3, 2).normalized()).toRotationMatrix();
  const Vector3d c(0.01, -0.02, 0.03);
  vfix_vf_element el = element(R, c);
  double P_pos[3], P_neg[3], D_pos[3], D_neg[3];
  for (int i = 0; i < 3; ++i) {
    el.k_pos[i] = 100.0 * (i + 1);
    el.k_neg[i] = 350.0 * (3 - i);
    el.b_pos[i] = 1.5 * (i + 1);
    el.b_neg[i] = 0.5 * (i + 2);
    el.a_pos[i] = 0.1 * (i - 1);
    el.a_neg[i] = -0.2 * i;
    el.deadband_pos[i] = 0.001 * i;
    el.deadband_neg[i] = 0.0015 * (2 - i);
    P_pos[i] = -el.k_pos[i];
    P_neg[i] = -el.k_neg[i];
    D_pos[i] = -el.b_pos[i];
    D_neg[i] = -el.b_neg[i];
  }
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3d p = c + 0.01 * Vector3d(std::sin(trial), std::cos(1.7 * trial), std::sin(2.3 * trial + 1));
    const Vector3d v = 0.1 * Vector3d(std::cos(trial), std::sin(0.7 * trial), std::cos(3.1 * trial));
    const Vector3d e = R.transpose() * (p - c), vc = R.transpose() * v;
    Vector3d F;
    for (int i = 0; i < 3; ++i) {
      if (e[i] > 0) {
        const double ei = std::max(e[i] - std::abs(el.deadband_pos[i]), 0.0);
        F[i] = P_pos[i] * ei + D_pos[i] * vc[i] + el.a_pos[i];
      } else {
        const double ei = std::min(e[i] + std::abs(el.deadband_neg[i]), 0.0);
        F[i] = P_neg[i] * ei + D_neg[i] * vc[i] + el.a_neg[i];
      }
    }
    expect_near(element_force(el, p, v), R * F, 1e-12);
  }
}

TEST(Algorithm1, IsotropicSymmetricElementIsASpringInAnyFrame) {
  // With the same gains on every axis and half, Algorithm 1 is the spring
  // -k (p - p_WC) - b v whatever Rc is: a property check on a generic
  // rotation, independent of the per-axis bookkeeping.
  const Mat3 R_WC = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3d p_WC(0.05, -0.02, 0.1);
  vfix_vf_element el = element(R_WC, p_WC);
  for (int i = 0; i < 3; ++i) {
    el.k_pos[i] = el.k_neg[i] = 250.0;
    el.b_pos[i] = el.b_neg[i] = 3.0;
  }
  const Vector3d p(0.08, 0.01, 0.05), v(0.1, -0.3, 0.2);
  expect_near(element_force(el, p, v), -250.0 * (p - p_WC) - 3.0 * v, 1e-12);
}

// ---------------------------------------------------------------------------
// Sums and saturation
// ---------------------------------------------------------------------------

TEST(Render, SumsElements) {
  std::array<vfix_vf_element, 2> els{element(), element(Mat3::Identity(), Vector3d(0.1, 0, 0))};
  els[0].k_neg[2] = 100.0;  // floor at z = 0
  els[1].k_neg[0] = 50.0;   // wall at x = 0.1
  // At (0, 0, -0.01): 1 N up from the floor, 50 * 0.1 = 5 N along +x.
  const RenderResult r = render(els, Vector3d(0, 0, -0.01), kRest, 100.0);
  expect_near(r.f_T_W, Vector3d(5.0, 0, 1.0), 1e-12);
  EXPECT_FALSE(r.saturated);
  EXPECT_NEAR(r.unsaturated_norm, std::sqrt(26.0), 1e-12);
  EXPECT_EQ(r.rejected, 0u);
}

TEST(Render, SumsThreeElementsInDifferentFrames) {
  // A floor (z up), a wall rotated 90 deg about z (its z_C = +z_W too, but
  // displaced), and a lateral rail along x_W (y both ways).
  const Mat3 Rz = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();
  const Mat3 Rx = Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitX()).toRotationMatrix();  // z_C = +y_W
  std::array<vfix_vf_element, 3> els{element(), element(Rz, Vector3d(0, 0, -0.001)),
                                     element(Rx, Vector3d(0, 0.002, 0))};
  els[0].k_neg[2] = 1000.0;            // floor at z = 0
  els[0].a_pos[2] = els[0].a_neg[2] = -0.5;
  els[1].k_neg[2] = 500.0;             // floor at z = -1 mm
  els[2].k_pos[2] = els[2].k_neg[2] = 200.0;  // spring along y_W to y = 2 mm
  // At (0, 0.005, -0.003):
  //   floor 0: e_z = -0.003: -0.5 + 3 = 2.5 N along +z
  //   floor 1: e_z = -0.002: 1.0 N along +z
  //   rail: e along z_C = y_W: 0.003: -0.6 N along +y_W
  const RenderResult r = render(els, Vector3d(0, 0.005, -0.003), kRest, 100.0);
  expect_near(r.f_T_W, Vector3d(0, -0.6, 3.5), 1e-12);
  EXPECT_EQ(r.rejected, 0u);
}

TEST(Render, SaturationAppliesToTheSumNotToEachElement) {
  std::array<vfix_vf_element, 2> els{element(), element()};
  els[0].a_neg[2] = 3.0;   // alone above the 2 N limit
  els[1].a_neg[2] = -2.0;  // the sum: 1 N, under it
  const RenderResult r = render(els, kRest, kRest, 2.0);
  expect_near(r.f_T_W, Vector3d(0, 0, 1.0), 1e-12);
  EXPECT_FALSE(r.saturated);
  EXPECT_NEAR(r.unsaturated_norm, 1.0, 1e-12);
}

TEST(Render, NoElementsNoForce) {
  const RenderResult r = render({}, Vector3d(1, 2, 3), Vector3d(4, 5, 6), 10.0);
  expect_near(r.f_T_W, Vector3d::Zero());
  EXPECT_FALSE(r.saturated);
  EXPECT_EQ(r.unsaturated_norm, 0.0);
}

TEST(Render, SaturatesTheMagnitudeAndKeepsTheDirection) {
  std::array<vfix_vf_element, 1> els{element()};
  els[0].k_neg[0] = els[0].k_neg[1] = 100.0;
  // e = (-0.03, -0.04, 0): f = (3, 4, 0), |f| = 5 N, limit 2 N -> (1.2, 1.6, 0).
  const RenderResult r = render(els, Vector3d(-0.03, -0.04, 0), kRest, 2.0);
  expect_near(r.f_T_W, Vector3d(1.2, 1.6, 0), 1e-12);
  EXPECT_TRUE(r.saturated);
  EXPECT_NEAR(r.unsaturated_norm, 5.0, 1e-12);
  EXPECT_NEAR(r.f_T_W.norm(), 2.0, 1e-12);
}

TEST(Render, AtTheLimitIsNotSaturated) {
  std::array<vfix_vf_element, 1> els{element()};
  els[0].a_neg[2] = 3.0;
  const RenderResult r = render(els, kRest, kRest, 3.0);
  expect_near(r.f_T_W, Vector3d(0, 0, 3.0));
  EXPECT_FALSE(r.saturated);
}

TEST(Render, NonPositiveOrNaNLimitAllowsNoForce) {
  std::array<vfix_vf_element, 1> els{element()};
  els[0].a_neg[2] = 1.0;
  for (double limit : {0.0, -1.0, kNaN}) {
    const RenderResult r = render(els, kRest, kRest, limit);
    expect_near(r.f_T_W, Vector3d::Zero());
    EXPECT_TRUE(r.saturated) << limit;
    EXPECT_NEAR(r.unsaturated_norm, 1.0, kTol);
  }
}

TEST(Render, InfiniteLimitMeansNoSaturation) {
  std::array<vfix_vf_element, 1> els{element()};
  els[0].a_neg[2] = 1e6;
  const RenderResult r = render(els, kRest, kRest, kInf);
  // An infinite limit is not finite: no force, the conservative reading.
  expect_near(r.f_T_W, Vector3d::Zero());
  EXPECT_TRUE(r.saturated);
}

// ---------------------------------------------------------------------------
// Non-finite input
// ---------------------------------------------------------------------------

TEST(Render, NaNToolStateGivesZeroForce) {
  std::array<vfix_vf_element, 1> els{element()};
  els[0].k_neg[2] = 100.0;
  for (const auto& [p, v] : {std::pair{Vector3d(0, 0, kNaN), kRest},
                             std::pair{Vector3d(0, 0, -0.01), Vector3d(kInf, 0, 0)}}) {
    const RenderResult r = render(els, p, v, 10.0);
    expect_near(r.f_T_W, Vector3d::Zero());
    EXPECT_FALSE(r.f_T_W.hasNaN());
    EXPECT_EQ(r.rejected, 1u);
    expect_near(element_force(els[0], p, v), Vector3d::Zero());
  }
}

TEST(Render, ElementWithANaNIsDroppedAndTheOthersStillRender) {
  std::array<vfix_vf_element, 2> els{element(), element()};
  els[0].k_neg[2] = 100.0;
  els[1].k_neg[2] = 100.0;
  els[1].k_pos[0] = kNaN;  // in the half not selected at this tool position
  const RenderResult r = render(els, Vector3d(0, 0, -0.01), kRest, 10.0);
  expect_near(r.f_T_W, Vector3d(0, 0, 1.0), 1e-12);
  EXPECT_EQ(r.rejected, 1u);
}

TEST(Render, NaNInTheFrameIsDropped) {
  std::array<vfix_vf_element, 1> els{element()};
  els[0].R_WC[4] = kNaN;
  els[0].a_neg[2] = 1.0;
  const RenderResult r = render(els, kRest, kRest, 10.0);
  expect_near(r.f_T_W, Vector3d::Zero());
  EXPECT_EQ(r.rejected, 1u);
}

TEST(Render, OverflowIsDroppedNotPassedOn) {
  std::array<vfix_vf_element, 2> els{element(), element()};
  els[0].k_neg[2] = 1e308;
  els[1].a_neg[2] = 0.5;
  // -1e308 * -10 overflows to inf in the first element; the second stays.
  const RenderResult r = render(els, Vector3d(0, 0, -10.0), kRest, 10.0);
  expect_near(r.f_T_W, Vector3d(0, 0, 0.5));
  EXPECT_EQ(r.rejected, 1u);
  EXPECT_TRUE(r.f_T_W.allFinite());
}

TEST(Render, SumThatOverflowsGivesZero) {
  std::array<vfix_vf_element, 2> els{element(), element()};
  els[0].a_neg[2] = 1.5e308;
  els[1].a_neg[2] = 1.5e308;
  const RenderResult r = render(els, kRest, kRest, 10.0);
  expect_near(r.f_T_W, Vector3d::Zero());
  EXPECT_TRUE(r.f_T_W.allFinite());
}

TEST(Render, HugeButFiniteSumSaturatesWithoutOverflowInTheNorm) {
  std::array<vfix_vf_element, 1> els{element()};
  els[0].a_neg[0] = 1e200;
  els[0].a_neg[1] = 1e200;
  const RenderResult r = render(els, kRest, kRest, 2.0);
  expect_near(r.f_T_W, Vector3d(std::sqrt(2.0), std::sqrt(2.0), 0), 1e-12);
  EXPECT_TRUE(r.saturated);
}

}  // namespace
