// The change of coordinates the registration runs in (Myronenko's
// cpd_normalize): u = (p - mean) / scale, scale the RMS distance to the mean.
// Threads: [any].
#pragma once

#include "register/cpd.hpp"

namespace vfix::reg {

struct Frame {
  Vec3 mean = Vec3::Zero();
  double scale = 1.0;  // m per normalised unit
  Points to_normalised(const Points& p) const;
  Points to_metres(const Points& u) const;
};

struct Normalised {
  Frame x, y;
};

// Throws std::invalid_argument when a set the mode uses has all its points at
// one place (its scale would be zero).
Normalised make_frames(const Points& X, const Points& Y, Normalisation mode);

}  // namespace vfix::reg
