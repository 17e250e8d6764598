// A raster (boustrophedon) scan pattern in a plane parallel to W's XY plane,
// as the paper's section 3.2 plans it ("a raster scan pattern coordinates
// P_XY ... combined with the current Z coordinate of the robot in real time
// were sent as command positions to the slave hybrid motion/force MLC").
// Lines run along +x and -x alternately, `spacing` apart along +y; the
// pattern is parameterised by arc length so that a constant speed is a
// constant ds/dt.
//
// Thread: any; noexcept, no allocation (closed form, no stored points).
#pragma once

#include <vfix/frames.hpp>

#include <cstdint>

namespace vfix::behaviors {

class Raster {
 public:
  // corner: the first line's start (x, y; z ignored), size: width along x
  // and height along y (m, >= 0), spacing > 0 (m).
  void configure(const Vec3& corner_W, double width, double height, double spacing) noexcept;

  double length() const noexcept { return length_; }  // m, the whole path
  uint32_t lines() const noexcept { return lines_; }
  // Point (x, y; z = 0) and unit tangent (z = 0) at arc length s, clamped to
  // [0, length()].
  Vec3 point(double s) const noexcept;
  Vec3 tangent(double s) const noexcept;

 private:
  // Which piece s falls on: line i (along x) or the step after line i.
  struct Piece {
    uint32_t line;
    bool step;
    double along;  // m into the piece
  };
  Piece locate(double s) const noexcept;

  Vec3 corner_ = Vec3::Zero();
  double width_ = 0, spacing_ = 0.001, length_ = 0;
  uint32_t lines_ = 1;
};

}  // namespace vfix::behaviors
