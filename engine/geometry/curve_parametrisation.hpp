// Which parameter value each data point gets before a fit: chord length,
// made robust for dense, noisy digitisations.
//
// Plain chord length fails when the point spacing is not much larger than
// the noise (a hand-held digitiser, the paper's Faro arm): each chord is
// then mostly noise, the parameter jitters, and a fit either follows the
// jitter (GCV picks near-interpolation) or is biased by it (a polynomial
// cannot follow a jittering parameter). Two standard remedies:
//  - the chord length is taken of a centred moving average of the points,
//    which keeps the parameter's scale but not the noise (on by default);
//  - foot-point correction (Hoschek 1988): after a fit, each point's
//    parameter moves to that of its closest point on the fit, and the fit is
//    repeated. The polynomial takes the foot's own parameter u, with which
//    the previous fit is still a candidate of the next, so the error cannot
//    grow: on by default there. Not for the smoothing spline: its freedom
//    is chosen afresh each pass, and the foot points, which carry the last
//    fit's wiggles, talk GCV into more of them (measured on dense noisy
//    data: dof 40, 155, 320, 890 over four passes). Off by default there;
//    when asked for, the spline takes the foot's arc length, so that its
//    parameter stays a chord length. docs/curves.md has the numbers.
// Parametrisation::chord_length() gives the textbook chord length, once.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "geometry/curve.hpp"

namespace vfix::geometry {

struct Parametrisation {
  // Points averaged for the chord length (made odd); 1: the points
  // themselves; 0: automatic, about n / 25.
  std::size_t window = 0;
  // Foot-point corrections after the first fit.
  int corrections = 0;

  static Parametrisation chord_length() { return {1, 0}; }
  static Parametrisation corrected(int passes = 4) { return {0, passes}; }
};

std::size_t parametrisation_window(std::size_t points, const Parametrisation& p) noexcept;

// Cumulative chord length (m) of the moving average of `points`. The ends
// are averaged over shrinking symmetric windows, so they stay the data's
// own end points.
std::vector<double> smoothed_chord_lengths(std::span<const Vec3> points, std::size_t window);

// Each point's closest point on `fit`, refined onto the exact fit: its arc
// length s (m), or the fit's own parameter u.
enum class FootParameter { arc_length, fit_parameter };
std::vector<double> foot_point_parameters(const Curve& fit, std::span<const Vec3> points, FootParameter which);

// The point order by parameter and the parameters in that order, made
// strictly increasing: ties (points past an end all project onto it) are
// spread by a small fraction of the mean spacing, so a spline's knot
// intervals stay well conditioned.
void sort_parameters(std::vector<double>& t, std::vector<std::size_t>& order);

}  // namespace vfix::geometry
