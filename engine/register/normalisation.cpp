#include "register/normalisation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vfix::reg {
namespace {

Frame frame_of(const Points& p, const char* name) {
  Frame f;
  f.mean = p.colwise().mean().transpose();
  f.scale = std::sqrt((p.rowwise() - f.mean.transpose()).squaredNorm() / static_cast<double>(p.rows()));
  // Relative to the coordinates' size: a set of one repeated point far from
  // the origin has a scale of rounding noise, not zero.
  if (!(f.scale > 1e-12 * (1.0 + f.mean.norm())))
    throw std::invalid_argument(std::string("cpd_register: the ") + name +
                                " has all its points at one place (nothing to register)");
  return f;
}

}  // namespace

Points Frame::to_normalised(const Points& p) const {
  return (p.rowwise() - mean.transpose()) / scale;
}

Points Frame::to_metres(const Points& u) const {
  return (u * scale).rowwise() + mean.transpose();
}

Normalised make_frames(const Points& X, const Points& Y, Normalisation mode) {
  Normalised n;
  switch (mode) {
    case Normalisation::separate:
      n.x = frame_of(X, "fixed set X");
      n.y = frame_of(Y, "moving set Y");
      break;
    case Normalisation::joint:
      n.y = frame_of(Y, "moving set Y");
      n.x = n.y;
      break;
    case Normalisation::none:
      break;
  }
  return n;
}

}  // namespace vfix::reg
