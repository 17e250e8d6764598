#include "common/raster.hpp"

#include <algorithm>
#include <cmath>

namespace vfix::behaviors {

void Raster::configure(const Vec3& corner_W, double width, double height,
                       double spacing) noexcept {
  corner_ = corner_W.allFinite() ? corner_W : Vec3::Zero();
  corner_.z() = 0;
  width_ = std::isfinite(width) && width > 0 ? width : 0.0;
  spacing_ = std::isfinite(spacing) && spacing > 0 ? spacing : 0.001;
  const double h = std::isfinite(height) && height > 0 ? height : 0.0;
  // The last line at most `height` from the first; 10^6 lines bound the
  // arithmetic against a silly ratio.
  lines_ = static_cast<uint32_t>(std::min(1e6, std::floor(h / spacing_ + 1e-9))) + 1;
  length_ = lines_ * width_ + (lines_ - 1) * spacing_;
}

Raster::Piece Raster::locate(double s) const noexcept {
  s = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, length_);
  const double period = width_ + spacing_;
  uint32_t i = period > 0 ? static_cast<uint32_t>(s / period) : 0;
  if (i >= lines_) i = lines_ - 1;
  double along = s - i * period;
  if (along <= width_ || i + 1 >= lines_) return Piece{i, false, std::min(along, width_)};
  return Piece{i, true, along - width_};
}

Vec3 Raster::point(double s) const noexcept {
  const Piece p = locate(s);
  const bool forward = (p.line % 2) == 0;
  const double y = corner_.y() + p.line * spacing_ + (p.step ? p.along : 0.0);
  double x;
  if (p.step) {
    x = corner_.x() + (forward ? width_ : 0.0);
  } else {
    x = corner_.x() + (forward ? p.along : width_ - p.along);
  }
  return Vec3(x, y, 0.0);
}

Vec3 Raster::tangent(double s) const noexcept {
  const Piece p = locate(s);
  if (p.step) return Vec3::UnitY();
  return (p.line % 2) == 0 ? Vec3(Vec3::UnitX()) : Vec3(-Vec3::UnitX());
}

}  // namespace vfix::behaviors
