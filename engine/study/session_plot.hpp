// `vfix plot`'s figure of a recorded session (docs/recording.md, "vfix
// plot"), drawn with study/raster.hpp like the study's figures: on the
// left, force over time (the master's commanded force, each fixture's,
// the slave's measured force) above distance over time (to the surface and
// to the path); on the right, the traced paths (the master tool's, the
// slave's) against the target curve, seen face on in the plane of the
// target's two principal axes. The modes' changes are dashed verticals in
// both time panels. The caller computes the series (the distances need the
// scene's models, which this room does not load): plain numbers in, an
// image out.
// Threads: [main]; allocates.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <vfix/frames.hpp>

#include "study/raster.hpp"

namespace vfix::study {

struct PlotSeries {
  std::string label;       // the legend's (drawn upper case)
  uint32_t colour = 0;     // 0xRRGGBB
  std::vector<double> v;   // one per SessionFigure::t; NaN: a gap
  int dash = 0;            // pixels on and off; 0: solid
  int thickness = 1;       // pixels; a thick series drawn first shows around the thin ones on it
};

struct SessionFigure {
  std::string title;                    // drawn above the panels
  std::vector<double> t;                // s, the samples' times, ascending
  std::vector<PlotSeries> force;        // N
  std::vector<PlotSeries> distance;     // mm
  // Drawn in the distance panel when `distance` is empty: why.
  std::string distance_note;
  // (t in s, name): the mode entered at t.
  std::vector<std::pair<double, std::string>> modes;
  std::vector<Vec3> target;             // m, the target curve in W; empty: none
  std::string target_label;             // its legend ("PATH")
  std::vector<Vec3> master, slave;      // m, in W, one per sample (slave may be empty)
};

struct FigureBox {
  int x = 0, y = 0, w = 0, h = 0;  // the panel's frame, pixels
};
struct SessionFigureLayout {
  FigureBox force, distance, path;
};

// The panels' frames in a width x height figure (what plot_session draws
// in; the tests count pixels in them).
SessionFigureLayout session_figure_layout(int width, int height);

// Width and height are clamped to [kMinSessionFigure, kMaxSessionFigure].
inline constexpr int kMinSessionFigure = 400, kMaxSessionFigure = 4000;
RgbImage plot_session(const SessionFigure& figure, int width = 1200, int height = 800);

}  // namespace vfix::study
