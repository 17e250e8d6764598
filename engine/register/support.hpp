// Where the data are, and how far a local registration field may reach: the
// guarantee that far from a partial scan the model stays where the rigid
// placement put it, whatever the local method (CPD included).
//
//   T(y) = g + b(g) (L(g) - g),   g = s R y + t   (register/registration.hpp)
//
// b(g) = 1 within `inner` of the nearest fixed point, 0 beyond `outer`, and
// the C^2 smootherstep of the distance between (6u^5 - 15u^4 + 10u^3 on
// u = (outer - d) / (outer - inner)). For d >= outer the product is exactly
// 0, so T(y) == g(y) bit for bit there. The strain the blend adds in the
// band is at most |L - g| * 1.875 / (outer - inner): 0.19 for a 3 mm local
// displacement over 30 mm.
//
// Frames: the fixed set's (the globally placed moving set lives there).
// Units m. Threads: [modeler] to build; const calls [any], concurrently.
#pragma once

#include <memory>

#include "register/cpd_transform.hpp"

namespace vfix::reg {

class KdTree;

struct SupportOptions {
  double crop = 0;         // m; 0: max(4 mm, 1.5 x median scan spacing): moving points this
                           // near the data take part in a local fit
  double blend_inner = 0;  // m; 0: max(10 mm, 2 x median scan spacing): full local field
  double blend_outer = 0;  // m; 0: inner + 30 mm: no local field beyond
};

// The radii an option set gives for a scan of this median spacing (m).
struct SupportRadii {
  double crop = 0, inner = 0, outer = 0;
};
SupportRadii support_radii(const SupportOptions& o, double median_spacing) noexcept;

// [modeler] The median nearest-neighbour distance of a point set (m); 0 for
// fewer than 2 points. Exact on up to 4 000 points, on an even subsample
// above (the spacing of a scan, not of each point).
double median_spacing(const Points& points);

class SupportBlend {
 public:
  SupportBlend() = default;  // b = 1 everywhere: no blend
  // Throws std::invalid_argument unless 0 <= inner < outer and `fixed` has
  // a row.
  SupportBlend(const Points& fixed, double inner, double outer);

  bool active() const noexcept { return tree_ != nullptr; }
  double weight(const Vec3& g) const;    // [any] in [0, 1]
  double distance(const Vec3& g) const;  // [any] to the nearest fixed point (m); 0 when inactive
  double inner() const noexcept { return inner_; }
  double outer() const noexcept { return outer_; }

 private:
  std::shared_ptr<const KdTree> tree_;  // shared: transforms are copied as values
  double inner_ = 0, outer_ = 0;
};

}  // namespace vfix::reg
