#include "cli/register_plot.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace vfix::cli {

namespace register_plot_impl {
namespace {

// 3x5 glyphs, one row a byte, the high of three bits on the left.
struct Glyph {
  char c;
  std::array<uint8_t, 5> rows;
};
constexpr std::array<Glyph, 39> kFont{{
    {'A', {2, 5, 7, 5, 5}}, {'B', {6, 5, 6, 5, 6}}, {'C', {3, 4, 4, 4, 3}}, {'D', {6, 5, 5, 5, 6}},
    {'E', {7, 4, 6, 4, 7}}, {'F', {7, 4, 6, 4, 4}}, {'G', {3, 4, 5, 5, 3}}, {'H', {5, 5, 7, 5, 5}},
    {'I', {7, 2, 2, 2, 7}}, {'J', {1, 1, 1, 5, 2}}, {'K', {5, 5, 6, 5, 5}}, {'L', {4, 4, 4, 4, 7}},
    {'M', {5, 7, 7, 5, 5}}, {'N', {6, 5, 5, 5, 5}}, {'O', {2, 5, 5, 5, 2}}, {'P', {6, 5, 6, 4, 4}},
    {'Q', {2, 5, 5, 6, 3}}, {'R', {6, 5, 6, 5, 5}}, {'S', {3, 4, 2, 1, 6}}, {'T', {7, 2, 2, 2, 2}},
    {'U', {5, 5, 5, 5, 7}}, {'V', {5, 5, 5, 5, 2}}, {'W', {5, 5, 7, 7, 5}}, {'X', {5, 5, 2, 5, 5}},
    {'Y', {5, 5, 2, 2, 2}}, {'Z', {7, 1, 2, 4, 7}}, {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}},
    {'2', {6, 1, 2, 4, 7}}, {'3', {6, 1, 2, 1, 6}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 6, 1, 6}},
    {'6', {3, 4, 7, 5, 7}}, {'7', {7, 1, 1, 2, 2}}, {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 6}},
    {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}}, {' ', {0, 0, 0, 0, 0}},
}};

void fill_rect(RgbImage& img, int x0, int y0, int w, int h, uint32_t c) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) img.set(x, y, c);
}

void frame(RgbImage& img, int x0, int y0, int w, int h, uint32_t c) {
  fill_rect(img, x0, y0, w, 1, c);
  fill_rect(img, x0, y0 + h - 1, w, 1, c);
  fill_rect(img, x0, y0, 1, h, c);
  fill_rect(img, x0 + w - 1, y0, 1, h, c);
}

// Every k-th point so that a panel draws at most `max` of a set: dots
// beyond that only cover each other.
template <class F>
void each_sampled(const std::vector<Eigen::Vector3d>& pts, std::size_t max, F&& f) {
  const std::size_t step = pts.size() > max ? (pts.size() + max - 1) / max : 1;
  for (std::size_t i = 0; i < pts.size(); i += step) f(pts[i]);
}

}  // namespace
}  // namespace register_plot_impl

void draw_text(RgbImage& img, int x, int y, const char* text, uint32_t colour, int scale) {
  using register_plot_impl::Glyph;
  using register_plot_impl::kFont;
  using register_plot_impl::fill_rect;
  for (const char* p = text; *p != '\0'; ++p) {
    const char c = (*p >= 'a' && *p <= 'z') ? static_cast<char>(*p - 'a' + 'A') : *p;
    for (const Glyph& g : kFont) {
      if (g.c != c) continue;
      for (int r = 0; r < 5; ++r)
        for (int b = 0; b < 3; ++b)
          if ((g.rows[static_cast<std::size_t>(r)] >> (2 - b)) & 1)
            fill_rect(img, x + b * scale, y + r * scale, scale, scale, colour);
      break;
    }
    x += 4 * scale;
  }
}

RgbImage plot_registration(const std::vector<Eigen::Vector3d>& fixed,
                           const std::vector<Eigen::Vector3d>& before,
                           const std::vector<Eigen::Vector3d>& after, int panel) {
  using register_plot_impl::fill_rect;
  using register_plot_impl::frame;
  using register_plot_impl::each_sampled;
  using C = RegisterPlotColours;
  panel = std::clamp(panel, 64, 2000);
  constexpr int kMargin = 12, kTitle = 20, kLegend = 22;
  const int w = 2 * panel + 3 * kMargin, h = kTitle + panel + kLegend + 2 * kMargin;
  RgbImage img(w, h, C::background);

  // The viewing plane: the fixed set's two principal axes (the moving set's
  // when the fixed one is empty), so that a flat scan is seen face on.
  const std::vector<Eigen::Vector3d>& ref = fixed.empty() ? before : fixed;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : ref) mean += p;
  if (!ref.empty()) mean /= static_cast<double>(ref.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : ref) cov += (p - mean) * (p - mean).transpose();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() == Eigen::Success && es.eigenvalues()(2) > 0) {
    u = es.eigenvectors().col(2);  // eigenvalues ascend: the last spreads most
    v = es.eigenvectors().col(1);
  }
  // One scale for both panels: the bounds of everything drawn.
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const auto* set : {&fixed, &before, &after})
    for (const auto& p : *set) {
      const double a = (p - mean).dot(u), b = (p - mean).dot(v);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      umin = std::min(umin, a), umax = std::max(umax, a);
      vmin = std::min(vmin, b), vmax = std::max(vmax, b);
    }
  const double span = std::max({umax - umin, vmax - vmin, 1e-300});
  const double k = (panel - 12) / span;
  const double uc = 0.5 * (umin + umax), vc = 0.5 * (vmin + vmax);

  const auto draw_panel = [&](int x0, const std::vector<Eigen::Vector3d>& moving, const char* title) {
    const int y0 = kMargin + kTitle;
    frame(img, x0, y0, panel, panel, C::frame);
    draw_text(img, x0, kMargin, title, C::text);
    const auto dot = [&](const Eigen::Vector3d& p, uint32_t c, int r) {
      const double a = (p - mean).dot(u), b = (p - mean).dot(v);
      if (!std::isfinite(a) || !std::isfinite(b)) return;
      // Screen y grows downwards: v up.
      const int px = x0 + panel / 2 + static_cast<int>(std::lround((a - uc) * k));
      const int py = y0 + panel / 2 - static_cast<int>(std::lround((b - vc) * k));
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
          if (px + dx > x0 && px + dx < x0 + panel - 1 && py + dy > y0 && py + dy < y0 + panel - 1)
            img.set(px + dx, py + dy, c);
    };
    each_sampled(fixed, 40000, [&](const Eigen::Vector3d& p) { dot(p, C::fixed, 1); });
    each_sampled(moving, 40000, [&](const Eigen::Vector3d& p) { dot(p, C::moving, 0); });
  };
  draw_panel(kMargin, before, "BEFORE");
  draw_panel(2 * kMargin + panel, after, "AFTER");

  // Legend: a swatch and a word per colour.
  const int ly = kMargin + kTitle + panel + 8;
  fill_rect(img, kMargin, ly, 10, 10, C::fixed);
  draw_text(img, kMargin + 16, ly, "FIXED", C::text);
  fill_rect(img, kMargin + 80, ly, 10, 10, C::moving);
  draw_text(img, kMargin + 96, ly, "MOVING", C::text);
  return img;
}

}  // namespace vfix::cli
