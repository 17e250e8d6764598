#include "study/session_plot.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace vfix::study {

namespace {

using Vec2 = Eigen::Vector2d;

constexpr uint32_t kBackground = 0xFFFFFF, kFrame = 0x808080, kText = 0x202020,
                   kModeLine = 0xB0B0B0;
constexpr int kMargin = 14, kTitle = 26, kHeader = 18, kModes = 14, kTicks = 18, kLeft = 56, kGap = 12;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

int clamp_px(double v, int lo, int hi) {
  if (!std::isfinite(v)) return lo;
  return static_cast<int>(std::lround(std::clamp(v, static_cast<double>(lo), static_cast<double>(hi))));
}

// The legend: one swatch and label per entry, right-aligned in the box's
// top-right corner.
void legend(RgbImage& img, const FigureBox& b, const std::vector<std::pair<std::string, uint32_t>>& entries) {
  int y = b.y + 6;
  for (const auto& [label, colour] : entries) {
    const std::string s = upper(label);
    const int tw = text_width(s);
    const int x = b.x + b.w - 8 - tw;
    fill_rect(img, x - 22, y + 4, 16, 3, colour);
    draw_text(img, x, y, s.c_str(), kText);
    y += 14;
  }
}

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void grow(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool ok() const { return lo <= hi; }
};

// A time panel: its frame, the time ticks below it, value ticks left of
// it, the modes' dashed verticals and each series drawn as its per-column
// extent (a column of thousands of ticks shows their minimum to maximum,
// so that a short spike is not lost to decimation).
void time_panel(RgbImage& img, const FigureBox& b, const std::string& title, const std::vector<double>& t,
                const std::vector<PlotSeries>& series, Range y, double t0, double t1,
                const std::vector<std::pair<double, std::string>>& modes, bool mode_labels, bool time_label) {
  frame_rect(img, b.x, b.y, b.w, b.h, kFrame);
  draw_text(img, b.x, b.y - kHeader - (mode_labels ? kModes : 0) + 4, title.c_str(), kText);
  if (!y.ok()) y = {0, 1};
  if (y.hi - y.lo < 1e-12) {
    y.lo -= 0.5;
    y.hi += 0.5;
  }
  const double pad = 0.06 * (y.hi - y.lo);
  y.lo -= pad;
  y.hi += pad;
  if (!(t1 > t0)) t1 = t0 + 1;
  const double kx = (b.w - 3) / (t1 - t0), ky = (b.h - 3) / (y.hi - y.lo);
  const auto X = [&](double tt) { return b.x + 1 + (tt - t0) * kx; };
  const auto Y = [&](double v) { return b.y + b.h - 2 - (v - y.lo) * ky; };
  const int top = b.y + 1, bottom = b.y + b.h - 2;

  const double ts = tick_step(t1 - t0, std::max(2, b.w / 90));
  for (double tt = std::ceil(t0 / ts) * ts; tt <= t1 + 1e-9; tt += ts) {
    const int px = clamp_px(X(tt), b.x, b.x + b.w - 1);
    fill_rect(img, px, b.y + b.h, 1, 4, kFrame);
    const std::string s = tick_text(tt, tick_decimals(ts));
    draw_text(img, px - text_width(s) / 2, b.y + b.h + 6, s.c_str(), kText);
  }
  if (time_label) {
    const std::string s = "TIME (S)";
    draw_text(img, b.x + b.w / 2 - text_width(s) / 2, b.y + b.h + 20, s.c_str(), kText);
  }
  const double vs = tick_step(y.hi - y.lo, std::max(2, b.h / 45));
  for (double v = std::ceil(y.lo / vs) * vs; v <= y.hi + 1e-12; v += vs) {
    const int py = clamp_px(Y(v), top, bottom);
    fill_rect(img, b.x - 4, py, 4, 1, kFrame);
    const std::string s = tick_text(v, tick_decimals(vs));
    draw_text(img, b.x - 6 - text_width(s), py - 5, s.c_str(), kText);
  }
  if (y.lo < 0 && y.hi > 0) {
    const int py = clamp_px(Y(0), top, bottom);
    draw_line(img, b.x + 1, py, b.x + b.w - 2, py, kModeLine, 1, 2);
  }
  // The modes, under the data; their names in the strip above the frame,
  // where neither the data nor the legend is (a name that would run into
  // the one before it is left out: its line still shows the change).
  int label_end = std::numeric_limits<int>::min();
  for (const auto& [tm, name] : modes) {
    if (tm < t0 || tm > t1) continue;
    const int px = clamp_px(X(tm), b.x + 1, b.x + b.w - 2);
    if (tm > t0) draw_line(img, px, top, px, bottom, kModeLine, 1, 4);
    if (!mode_labels) continue;
    const std::string s = upper(name);
    const int x = std::min(px + 3, b.x + b.w - text_width(s));
    if (x <= label_end + 6) continue;
    draw_text(img, x, b.y - kModes + 1, s.c_str(), kFrame);
    label_end = x + text_width(s);
  }

  for (const PlotSeries& s : series) {
    const std::size_t n = std::min(t.size(), s.v.size());
    bool have_prev = false;
    int col = std::numeric_limits<int>::min();
    double first = 0, last = 0, lo = 0, hi = 0, prev_last = 0;
    int prev_col = 0;
    double run = 0;  // the dash pattern's position along the connecting segments
    const auto flush = [&]() {
      if (col == std::numeric_limits<int>::min()) return;
      const int y_lo = clamp_px(Y(lo), top, bottom), y_hi = clamp_px(Y(hi), top, bottom);
      const bool on = s.dash <= 0 || static_cast<long>(run / s.dash) % 2 == 0;
      if (have_prev) {
        const int ya = clamp_px(Y(prev_last), top, bottom), yb = clamp_px(Y(first), top, bottom);
        run += std::hypot(col - prev_col, yb - ya);
        if (on) draw_line(img, prev_col, ya, col, yb, s.colour, s.thickness);
      }
      if (on) draw_line(img, col, y_hi, col, y_lo, s.colour, s.thickness);
      have_prev = true;
      prev_col = col;
      prev_last = last;
    };
    for (std::size_t i = 0; i < n; ++i) {
      const double v = s.v[i];
      if (!std::isfinite(v) || !std::isfinite(t[i])) {
        flush();
        col = std::numeric_limits<int>::min();
        have_prev = false;  // a gap
        continue;
      }
      const int c = clamp_px(X(t[i]), b.x + 1, b.x + b.w - 2);
      if (c != col) {
        flush();
        col = c;
        first = last = lo = hi = v;
      } else {
        last = v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    flush();
  }
  std::vector<std::pair<std::string, uint32_t>> entries;
  for (const PlotSeries& s : series) entries.emplace_back(s.label, s.colour);
  legend(img, b, entries);
}

// Two axes of a plane seen face on: the two most spread principal axes of
// `ref`, and its mean. Identity (x, y) when `ref` has no spread.
struct Plane {
  Vec3 mean = Vec3::Zero();
  Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY();
};

Plane plane_of(const std::vector<Vec3>& ref) {
  Plane pl;
  std::size_t n = 0;
  for (const Vec3& p : ref)
    if (p.allFinite()) {
      pl.mean += p;
      ++n;
    }
  if (n == 0) return pl;
  pl.mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : ref)
    if (p.allFinite()) cov += (p - pl.mean) * (p - pl.mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() == Eigen::Success && es.eigenvalues()(2) > 0) {
    pl.e1 = es.eigenvectors().col(2);
    pl.e2 = es.eigenvectors().col(1);
    // A stable orientation: e1 from the reference's first point to its last.
    if (pl.e1.dot(ref.back() - ref.front()) < 0) pl.e1 = -pl.e1;
    // Right-handed with the least-spread axis pointing up (+z of W when the
    // curve lies on a table-like surface): the view from above.
    const Vec3 e3 = pl.e1.cross(pl.e2);
    if (e3.z() < 0) pl.e2 = -pl.e2;
  }
  return pl;
}

void path_panel(RgbImage& img, const FigureBox& b, const SessionFigure& f) {
  frame_rect(img, b.x, b.y, b.w, b.h, kFrame);
  const bool have_target = !f.target.empty();
  draw_text(img, b.x, b.y - kHeader - kModes + 4,
            have_target ? "PATH (MM, IN THE TARGET'S PLANE)" : "PATH (MM, IN THE TOOL'S PLANE)", kText);
  const Plane pl = plane_of(have_target ? f.target : f.master);
  const auto proj = [&](const Vec3& p) { return Vec2((p - pl.mean).dot(pl.e1), (p - pl.mean).dot(pl.e2)); };
  Range rx, ry;
  for (const auto* set : {&f.target, &f.master, &f.slave})
    for (const Vec3& p : *set) {
      if (!p.allFinite()) continue;
      const Vec2 q = proj(p);
      rx.grow(q.x());
      ry.grow(q.y());
    }
  if (!rx.ok()) rx = ry = {-0.01, 0.01};
  const double span = std::max({rx.hi - rx.lo, ry.hi - ry.lo, 1e-4});
  const double pad = 0.06 * span;
  // One scale for both axes (pixels per metre): the shapes are true.
  const double k = std::min((b.w - 3) / (rx.hi - rx.lo + 2 * pad), (b.h - 3) / (ry.hi - ry.lo + 2 * pad));
  const double cx = 0.5 * (rx.lo + rx.hi), cy = 0.5 * (ry.lo + ry.hi);
  const double ox = b.x + 1 + 0.5 * (b.w - 3), oy = b.y + 1 + 0.5 * (b.h - 3);
  const auto X = [&](double e1) { return ox + (e1 - cx) * k; };
  const auto Y = [&](double e2) { return oy - (e2 - cy) * k; };
  const int left = b.x + 1, right = b.x + b.w - 2, top = b.y + 1, bottom = b.y + b.h - 2;
  const auto inside = [&](double x, double y) { return x >= left && x <= right && y >= top && y <= bottom; };

  const double x_lo = cx - (ox - left) / k, x_hi = cx + (right - ox) / k;
  const double y_lo = cy - (bottom - oy) / k, y_hi = cy + (oy - top) / k;
  const double step = tick_step((x_hi - x_lo) * 1e3, std::max(2, b.w / 90));
  for (double v = std::ceil(x_lo * 1e3 / step) * step; v <= x_hi * 1e3; v += step) {
    const int px = clamp_px(X(v * 1e-3), left, right);
    fill_rect(img, px, b.y + b.h, 1, 4, kFrame);
    const std::string s = tick_text(v, tick_decimals(step));
    draw_text(img, px - text_width(s) / 2, b.y + b.h + 6, s.c_str(), kText);
  }
  const double ystep = tick_step((y_hi - y_lo) * 1e3, std::max(2, b.h / 60));
  for (double v = std::ceil(y_lo * 1e3 / ystep) * ystep; v <= y_hi * 1e3; v += ystep) {
    const int py = clamp_px(Y(v * 1e-3), top, bottom);
    fill_rect(img, b.x - 4, py, 4, 1, kFrame);
    const std::string s = tick_text(v, tick_decimals(ystep));
    draw_text(img, b.x - 6 - text_width(s), py - 5, s.c_str(), kText);
  }

  const auto polyline = [&](const std::vector<Vec3>& pts, uint32_t colour, int thick) {
    // A step of a pixel is enough: ~1000 samples a second mostly overlap.
    bool have = false;
    double px = 0, py = 0;
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (!pts[j].allFinite()) {
        have = false;
        continue;
      }
      const Vec2 q = proj(pts[j]);
      const double x = X(q.x()), y = Y(q.y());
      if (!have) {
        px = x;
        py = y;
        have = true;
        continue;
      }
      if (std::hypot(x - px, y - py) < 1.0 && j + 1 != pts.size()) continue;
      if (inside(px, py) && inside(x, y)) draw_line(img, px, py, x, y, colour, thick);
      px = x;
      py = y;
    }
  };
  constexpr uint32_t kTarget = 0x000000, kMaster = 0x1F77B4, kSlave = 0xFF7F0E;
  polyline(f.target, kTarget, 3);
  polyline(f.slave, kSlave, 1);
  polyline(f.master, kMaster, 1);
  std::vector<std::pair<std::string, uint32_t>> entries;
  if (have_target) entries.emplace_back(f.target_label.empty() ? "target" : f.target_label, kTarget);
  entries.emplace_back("master tool", kMaster);
  if (!f.slave.empty()) entries.emplace_back("slave", kSlave);
  legend(img, b, entries);
}

}  // namespace

SessionFigureLayout session_figure_layout(int width, int height) {
  width = std::clamp(width, kMinSessionFigure, kMaxSessionFigure);
  height = std::clamp(height, kMinSessionFigure, kMaxSessionFigure);
  SessionFigureLayout l;
  const int top = kMargin + kTitle + kHeader + kModes;
  const int bottom = kMargin + kTicks + 16;  // ticks and the axis label
  const int left_w = static_cast<int>(std::lround(0.58 * width)) - kLeft;
  // Two time panels, one above the other, each with its ticks and header.
  const int between = kTicks + kHeader + kGap;
  const int ph = std::max(40, (height - top - bottom - between) / 2);
  l.force = {kLeft, top, left_w, ph};
  l.distance = {kLeft, top + ph + between, left_w, ph};
  const int px = kLeft + left_w + kLeft + kGap;
  l.path = {px, top, std::max(40, width - kMargin - px), std::max(40, height - top - bottom)};
  return l;
}

RgbImage plot_session(const SessionFigure& f, int width, int height) {
  width = std::clamp(width, kMinSessionFigure, kMaxSessionFigure);
  height = std::clamp(height, kMinSessionFigure, kMaxSessionFigure);
  RgbImage img(width, height, kBackground);
  const SessionFigureLayout l = session_figure_layout(width, height);
  draw_text(img, kLeft, kMargin, upper(f.title).c_str(), kText, 2);

  Range tr;
  for (double t : f.t) tr.grow(t);
  const double t0 = tr.ok() ? tr.lo : 0, t1 = tr.ok() ? tr.hi : 1;
  Range fr;
  fr.grow(0);  // forces from zero: magnitudes
  for (const PlotSeries& s : f.force)
    for (double v : s.v) fr.grow(v);
  time_panel(img, l.force, "FORCE (N)", f.t, f.force, fr, t0, t1, f.modes, true, false);
  Range dr;
  for (const PlotSeries& s : f.distance)
    for (double v : s.v) dr.grow(v);
  time_panel(img, l.distance, "DISTANCE OF THE MASTER TOOL (MM)", f.t, f.distance, dr, t0, t1, f.modes, false, true);
  if (f.distance.empty() && !f.distance_note.empty()) {
    const std::string s = upper(f.distance_note);
    draw_text(img, l.distance.x + l.distance.w / 2 - text_width(s) / 2, l.distance.y + l.distance.h / 2 - 5,
              s.c_str(), kFrame);
  }
  path_panel(img, l.path, f);
  return img;
}

}  // namespace vfix::study
