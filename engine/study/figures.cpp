#include "study/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "study/stats.hpp"

namespace vfix::study {

namespace {

using C = FigureColours;

std::string fmt(double v, int decimals) { return tick_text(v, decimals); }
double nice_step(double span, int want) { return tick_step(span, want); }
int decimals_for(double step) { return tick_decimals(step); }

}  // namespace

RgbImage plot_paths(const PaperReference& ref, const Crop& crop, const std::vector<PathPanel>& panels,
                    int panel) {
  panel = std::clamp(panel, 160, 1600);
  const double lo_e1 = crop.kind == Crop::Kind::ends ? -crop.margin : crop.lo;
  const double hi_e1 = crop.kind == Crop::Kind::ends ? ref.chord + crop.margin : crop.hi;
  // One scale for every panel: the fit, the crop, and what was traced.
  double x0 = std::min(lo_e1, 0.0), x1 = std::max(hi_e1, ref.chord);
  double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
  const auto grow = [&](const Vec3& p) {
    const Vec2 q = ref.to_plane(p);
    if (!q.allFinite()) return;
    y0 = std::min(y0, q.y());
    y1 = std::max(y1, q.y());
  };
  for (const Vec3& p : ref.fit_samples) grow(p);
  for (const Vec3& p : ref.truth_points) grow(p);
  for (const PathPanel& pp : panels) {
    for (const Vec3& p : pp.fixture_curve) grow(p);
    for (const PathTrace& t : pp.traces)
      for (const Vec3& p : t.path) grow(p);
  }
  if (!(y0 <= y1)) y0 = y1 = 0;
  const double pad = 0.05 * (x1 - x0) + 1e-3;
  x0 -= pad;
  x1 += pad;
  y0 -= pad;
  y1 += pad;
  constexpr int kMargin = 14, kTitle = 22, kAxis = 34, kLeft = 40;
  const double k = (panel - 2) / (x1 - x0);  // pixels per metre
  const int ph = std::clamp(static_cast<int>(std::ceil((y1 - y0) * k)) + 2, 80, 4 * panel);
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const int w = kLeft + n * panel + (n - 1) * kMargin + kMargin;
  const int h = kMargin + kTitle + ph + kAxis + 22 + kMargin;
  RgbImage img(w, h, C::background);

  const double step = nice_step((x1 - x0) * 1e3, 6), ystep = nice_step((y1 - y0) * 1e3, 4);
  for (int i = 0; i < n; ++i) {
    const int px0 = kLeft + i * (panel + kMargin), py0 = kMargin + kTitle;
    const auto X = [&](double e1) { return px0 + 1 + (e1 - x0) * k; };
    const auto Y = [&](double e2) { return py0 + ph - 1 - (e2 - y0) * k; };
    const auto inside = [&](double x, double y) {
      return x > px0 && x < px0 + panel - 1 && y > py0 && y < py0 + ph - 1;
    };
    // Dashes run along the whole polyline: its segments are often shorter
    // than a dash, so each segment is on or off by the length before it.
    const auto polyline = [&](const std::vector<Vec3>& pts, uint32_t c, int thick, int dash) {
      double run = 0;
      for (std::size_t j = 1; j < pts.size(); ++j) {
        const Vec2 a = ref.to_plane(pts[j - 1]), b = ref.to_plane(pts[j]);
        if (!a.allFinite() || !b.allFinite()) continue;
        const double ax = X(a.x()), ay = Y(a.y()), bx = X(b.x()), by = Y(b.y());
        const double len = std::hypot(bx - ax, by - ay);
        const bool on = dash <= 0 || static_cast<long>(run / dash) % 2 == 0;
        run += len;
        if (!on) continue;
        if (inside(ax, ay) && inside(bx, by)) draw_line(img, ax, ay, bx, by, c, thick, len > 2 * dash ? dash : 0);
      }
    };
    frame_rect(img, px0, py0, panel, ph, C::frame);
    // Ticks along e1 (mm), below the panel; e2 on the first panel's left.
    for (double t = std::ceil(x0 * 1e3 / step) * step; t <= x1 * 1e3; t += step) {
      const int tx = static_cast<int>(std::lround(X(t * 1e-3)));
      fill_rect(img, tx, py0 + ph, 1, 4, C::frame);
      const std::string s = fmt(t, decimals_for(step));
      draw_text(img, tx - text_width(s) / 2, py0 + ph + 6, s.c_str(), C::text);
    }
    if (i == 0)
      for (double t = std::ceil(y0 * 1e3 / ystep) * ystep; t <= y1 * 1e3; t += ystep) {
        const int ty = static_cast<int>(std::lround(Y(t * 1e-3)));
        fill_rect(img, px0 - 4, ty, 4, 1, C::frame);
        const std::string s = fmt(t, decimals_for(ystep));
        draw_text(img, px0 - 6 - text_width(s), ty - 5, s.c_str(), C::text);
      }
    draw_text(img, px0 + panel / 2 - text_width("E1 (MM)") / 2, py0 + ph + 20, "E1 (MM)", C::text);
    if (i >= static_cast<int>(panels.size())) continue;
    const PathPanel& pp = panels[static_cast<std::size_t>(i)];
    draw_text(img, px0, kMargin, pp.condition.c_str(), C::text, 3);
    // Back to front: crop bounds, traces, fixture, fit, the digitised points.
    for (double e : {lo_e1, hi_e1}) draw_line(img, X(e), py0 + 1, X(e), py0 + ph - 2, C::crop, 1, 4);
    for (const PathTrace& t : pp.traces) {
      // Every sample would be ~1000 a second: a step of ~0.2 mm on screen is enough.
      std::vector<Vec3> thin;
      for (std::size_t j = 0; j < t.path.size(); ++j)
        if (thin.empty() || (t.path[j] - thin.back()).norm() * k >= 2.0 || j + 1 == t.path.size())
          thin.push_back(t.path[j]);
      polyline(thin, C::subject(t.subject), 1, 0);
    }
    polyline(pp.fixture_curve, C::fixture, 2, 6);
    polyline(ref.fit_samples, C::fit, 2, 0);
    // The digitised points on top, so that the fit does not hide them.
    for (const Vec3& p : ref.truth_points) {
      const Vec2 q = ref.to_plane(p);
      // One pixel each: a digitiser's few hundred points would bury the fit.
      if (inside(X(q.x()), Y(q.y())))
        img.set(static_cast<int>(std::lround(X(q.x()))), static_cast<int>(std::lround(Y(q.y()))), C::truth_points);
    }
  }
  draw_text(img, kLeft, h - kMargin - 10,
            ("GREY: TRUTH POINTS. BLACK: BERNSTEIN FIT. BLUE: FIXTURE CURVE. RED: CROP " + crop.describe())
                .c_str(),
            C::frame);
  return img;
}

RgbImage plot_error_time(const std::vector<MetricPanel>& panels, ErrorTimeLayout* layout, int pw, int ph) {
  pw = std::clamp(pw, 200, 1600);
  ph = std::clamp(ph, 160, 1600);
  constexpr int kMargin = 14, kTitle = 24, kLeft = 48, kBottom = 30, kLegend = 20;
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const int w = n * (kLeft + pw) + kMargin;
  const int h = kMargin + kTitle + ph + kBottom + kLegend + 12 + kMargin;
  RgbImage img(w, h, C::background);
  if (layout != nullptr) layout->mean_px.assign(panels.size(), {});

  for (std::size_t i = 0; i < panels.size(); ++i) {
    const MetricPanel& m = panels[i];
    const int px0 = kLeft + static_cast<int>(i) * (kLeft + pw), py0 = kMargin + kTitle;
    frame_rect(img, px0, py0, pw, ph, C::frame);
    draw_text(img, px0, kMargin, m.title.c_str(), C::text, 2);
    const std::size_t nc = m.conditions.size(), ns = m.subjects.size();

    // The summaries first: they set the y range too.
    struct Cond {
      std::vector<double> subject_means;
      TTest subj, pooled;
    };
    std::vector<Cond> cs(nc);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const auto grow = [&](double v) {
      if (!std::isfinite(v)) return;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    };
    for (std::size_t c = 0; c < nc && c < m.values.size(); ++c) {
      std::vector<double> all;
      for (std::size_t s = 0; s < m.values[c].size(); ++s) {
        const Summary sm = summarise(m.values[c][s]);
        cs[c].subject_means.push_back(sm.n > 0 ? sm.mean : std::nan(""));
        for (double v : m.values[c][s]) {
          grow(v);
          if (std::isfinite(v)) all.push_back(v);
        }
      }
      cs[c].subj = one_sample_t(cs[c].subject_means);
      cs[c].pooled = one_sample_t(all);
      if (cs[c].subj.valid) {
        grow(cs[c].subj.ci_lo);
        grow(cs[c].subj.ci_hi);
      }
      if (cs[c].pooled.valid) {
        grow(cs[c].pooled.ci_lo);
        grow(cs[c].pooled.ci_hi);
      }
      const auto pm = m.paper_means.find(m.conditions[c]);
      if (pm != m.paper_means.end())
        for (double v : pm->second) grow(v);
    }
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
    const double pad = 0.08 * (hi - lo);
    lo -= pad;
    hi += pad;
    const auto Y = [&](double v) { return py0 + ph - 1 - (v - lo) / (hi - lo) * (ph - 2); };
    const double step = nice_step(hi - lo, 5);
    for (double t = std::ceil(lo / step) * step; t <= hi; t += step) {
      const int ty = static_cast<int>(std::lround(Y(t)));
      fill_rect(img, px0 - 4, ty, 4, 1, C::frame);
      const std::string s = fmt(t, decimals_for(step));
      draw_text(img, px0 - 6 - text_width(s), ty - 5, s.c_str(), C::text);
    }
    const double slot = static_cast<double>(pw) / static_cast<double>(std::max<std::size_t>(nc, 1));
    const double spread = std::min(slot * 0.6, 24.0 * static_cast<double>(std::max<std::size_t>(ns, 1)));
    if (layout != nullptr) layout->mean_px[i].assign(nc, {-1, -1});
    for (std::size_t c = 0; c < nc; ++c) {
      const double xc = px0 + slot * (static_cast<double>(c) + 0.5);
      const std::string& name = m.conditions[c];
      draw_text(img, static_cast<int>(xc) - text_width(name) / 2, py0 + ph + 8, name.c_str(), C::text);
      const auto sx = [&](std::size_t s) {
        return ns <= 1 ? xc - slot * 0.15
                       : xc - slot * 0.15 - spread / 2 + spread * static_cast<double>(s) / static_cast<double>(ns - 1) * 0.7;
      };
      for (std::size_t s = 0; s < ns && c < m.values.size() && s < m.values[c].size(); ++s) {
        const std::vector<double>& v = m.values[c][s];
        for (std::size_t k = 0; k < v.size(); ++k) {
          // A fixed jitter by trial index: the same picture every run.
          const double jx = (static_cast<double>(k % 5) - 2.0) * 1.5;
          draw_marker(img, sx(s) + jx, Y(v[k]), Marker::dot, 1, C::subject(s));
        }
        if (s < cs[c].subject_means.size())
          draw_marker(img, sx(s), Y(cs[c].subject_means[s]), Marker::disc, 5, C::subject(s));
      }
      const auto pm = m.paper_means.find(name);
      if (pm != m.paper_means.end())
        for (std::size_t s = 0; s < pm->second.size(); ++s)
          draw_marker(img, sx(s), Y(pm->second[s]), Marker::circle, 8, C::paper);
      const double xm = xc + slot * 0.22;
      if (cs[c].subj.valid) draw_error_bar(img, xm, Y(cs[c].subj.ci_lo), Y(cs[c].subj.ci_hi), C::mean, 3, 10);
      if (cs[c].pooled.valid)
        draw_error_bar(img, xm + 12, Y(cs[c].pooled.ci_lo), Y(cs[c].pooled.ci_hi), C::mean, 1, 6);
      const Summary all_subjects = summarise(cs[c].subject_means);
      if (all_subjects.n > 0) {
        draw_marker(img, xm, Y(all_subjects.mean), Marker::square, 4, C::mean);
        if (layout != nullptr)
          layout->mean_px[i][c] = {static_cast<int>(std::lround(xm)),
                                   static_cast<int>(std::lround(Y(all_subjects.mean)))};
      }
    }
  }
  draw_text(img, kLeft, h - kMargin - 10,
            "DOTS: TRIALS. DISCS: SUBJECT MEANS. SQUARE: MEAN, 95% CI THICK: SUBJECTS, THIN: POOLED",
            C::frame);
  draw_text(img, kLeft, h - kMargin + 2, "RED RINGS: THE PAPER'S SUBJECT MEANS", C::paper);
  return img;
}

}  // namespace vfix::study
