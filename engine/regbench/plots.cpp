#include "regbench/plots.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <system_error>

namespace vfix::regbench {

namespace {
namespace plots_detail {

using study::Marker;
using study::RgbImage;

constexpr uint32_t kBackground = 0xFFFFFF, kFrame = 0x333333, kText = 0x222222, kGrid = 0xE4E4E4,
                   kReference = 0xB00020, kNote = 0x666666;
constexpr int kMargin = 16;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string plot_fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

// A tick label without trailing zeros: 0.05, 0.1, 1, 20.
std::string tick_label(double v) {
  std::string s = plot_fmt("%.2f", v);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::vector<Method> methods_present(std::span<const CaseResult> results, const BenchOptions& options,
                                    bool with_identity) {
  std::vector<Method> v;
  for (Method m : options.methods) {
    if (m == Method::identity && !with_identity) continue;
    if (std::find(v.begin(), v.end(), m) != v.end()) continue;
    if (std::any_of(results.begin(), results.end(), [&](const CaseResult& r) { return r.method == m; }))
      v.push_back(m);
  }
  return v;
}

double median_of(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Scatter {
  std::string title, subtitle, y_label;
  double lo = 0.05, hi = 50;            // the log axis
  std::vector<double> ticks;
  double reference = 1;                 // the dashed rule line
  std::string reference_label;
  bool with_identity = true;
  // The value of a result on the axis (its units); nullopt: not drawn.
  std::function<std::optional<double>(const CaseResult&)> value;
  std::string median_unit;              // " MM" or ""
  std::vector<std::string> notes;       // caption lines under the axis
};

RgbImage draw_scatter(std::span<const CaseResult> results, const BenchOptions& options, const Scatter& sc) {
  const std::vector<Method> methods = methods_present(results, options, sc.with_identity);
  std::vector<int> cases;
  for (const CaseResult& r : results) cases.push_back(r.spec.index);
  std::sort(cases.begin(), cases.end());
  cases.erase(std::unique(cases.begin(), cases.end()), cases.end());
  const int n = std::max<int>(1, static_cast<int>(cases.size()));

  constexpr int kLeft = 64, kTop = kMargin + 24 + 18 + 18, kPlotH = 360, kLegendW = 250;
  const int pw = std::clamp(n * std::max<int>(10, 3 * static_cast<int>(methods.size())), 480, 1500);
  const double slot = static_cast<double>(pw - 2) / n;
  const int legend_x = kLeft + pw + 20;
  const int w = legend_x + kLegendW + kMargin;
  const int notes_y = kTop + kPlotH + 36;
  const int h = notes_y + static_cast<int>(sc.notes.size()) * 14 + kMargin;
  RgbImage img(w, h, kBackground);

  const double l0 = std::log10(sc.lo), l1 = std::log10(sc.hi);
  const auto Y = [&](double v) { return kTop + kPlotH - 1 - (std::log10(v) - l0) / (l1 - l0) * (kPlotH - 2); };
  const auto X = [&](int pos) { return kLeft + 1 + (pos + 0.5) * slot; };

  study::draw_text(img, kMargin, kMargin, upper(sc.title).c_str(), kText, 3);
  study::draw_text(img, kMargin, kMargin + 22, upper(sc.subtitle).c_str(), kNote, 2);
  // Grid and ticks of the log axis.
  for (double t : sc.ticks) {
    const int ty = static_cast<int>(std::lround(Y(t)));
    study::fill_rect(img, kLeft + 1, ty, pw - 2, 1, kGrid);
    study::fill_rect(img, kLeft - 4, ty, 4, 1, kFrame);
    const std::string s = tick_label(t);
    study::draw_text(img, kLeft - 7 - study::text_width(s), ty - 5, s.c_str(), kText);
  }
  study::draw_text(img, kMargin, kTop - 14, upper(sc.y_label).c_str(), kText);
  study::frame_rect(img, kLeft, kTop, pw, kPlotH, kFrame);
  // Case ticks: about 10 labelled.
  const int every = std::max(1, (n + 9) / 10);
  for (int pos = 0; pos < n && pos < static_cast<int>(cases.size()); ++pos) {
    const int tx = static_cast<int>(std::lround(X(pos)));
    const bool labelled = pos % every == 0;
    study::fill_rect(img, tx, kTop + kPlotH, 1, labelled ? 4 : 2, kFrame);
    if (labelled) {
      const std::string s = std::to_string(cases[static_cast<size_t>(pos)]);
      study::draw_text(img, tx - study::text_width(s) / 2, kTop + kPlotH + 6, s.c_str(), kText);
    }
  }
  study::draw_text(img, kLeft + pw / 2 - study::text_width("CASE") / 2, kTop + kPlotH + 20, "CASE", kText);

  // The rule's line.
  const double ry = Y(sc.reference);
  study::draw_line(img, kLeft + 1, ry, kLeft + pw - 2, ry, kReference, 1, 6);
  study::draw_text(img, kLeft + pw - 4 - study::text_width(sc.reference_label), static_cast<int>(ry) + 4,
                   sc.reference_label.c_str(), kReference);

  // The points: each method a little offset within its case's slot, so that
  // methods with equal values stay visible side by side.
  const int m = std::max<int>(1, static_cast<int>(methods.size()));
  const int radius = std::clamp(static_cast<int>(slot * 0.7 / (2 * m)), 1, 4);
  const double spread = std::min(slot * 0.7, (2.0 * radius + 2) * (m - 1));
  std::vector<double> medians;
  for (int mi = 0; mi < static_cast<int>(methods.size()); ++mi) {
    const Method meth = methods[static_cast<size_t>(mi)];
    const uint32_t colour = method_colour(meth);
    const double dx = m > 1 ? (mi - 0.5 * (m - 1)) * spread / (m - 1) : 0;
    std::vector<double> values;
    for (const CaseResult& r : results) {
      if (r.method != meth) continue;
      const std::optional<double> v = sc.value(r);
      if (!v || !std::isfinite(*v)) continue;
      values.push_back(*v);
      const int pos = static_cast<int>(std::lower_bound(cases.begin(), cases.end(), r.spec.index) - cases.begin());
      const double x = X(pos) + dx;
      if (*v < sc.lo || *v > sc.hi) {
        study::draw_marker(img, x, Y(std::clamp(*v, sc.lo, sc.hi)), Marker::circle, radius + 2, colour);
      } else {
        study::draw_marker(img, x, Y(*v), radius > 1 ? Marker::disc : Marker::dot, radius, colour);
      }
    }
    medians.push_back(median_of(values));
  }
  // Medians on top of the points, and the legend.
  for (int mi = 0; mi < static_cast<int>(methods.size()); ++mi) {
    const Method meth = methods[static_cast<size_t>(mi)];
    const uint32_t colour = method_colour(meth);
    const double med = medians[static_cast<size_t>(mi)];
    if (std::isfinite(med)) {
      const double my = Y(std::clamp(med, sc.lo, sc.hi));
      study::draw_line(img, kLeft + 1, my, kLeft + pw - 2, my, colour, 2, 8);
    }
    const int ly = kTop + 6 + mi * 20;
    study::draw_marker(img, legend_x + 5, ly + 5, Marker::disc, 4, colour);
    study::draw_line(img, legend_x + 14, ly + 5, legend_x + 30, ly + 5, colour, 2, 0);
    const std::string label = upper(name(meth)) + "  MEDIAN " +
                              (std::isfinite(med) ? plot_fmt(med < 10 ? "%.2f" : "%.1f", med) : std::string("-")) +
                              sc.median_unit;
    study::draw_text(img, legend_x + 36, ly, label.c_str(), kText);
  }
  const int ly = kTop + 6 + static_cast<int>(methods.size()) * 20 + 10;
  study::draw_marker(img, legend_x + 5, ly + 5, Marker::circle, 4, kNote);
  study::draw_text(img, legend_x + 16, ly, "BEYOND THE AXIS", kNote);
  study::draw_line(img, legend_x, ly + 25, legend_x + 30, ly + 25, kReference, 1, 6);
  study::draw_text(img, legend_x + 36, ly + 20, upper(sc.reference_label).c_str(), kReference);
  for (size_t k = 0; k < sc.notes.size(); ++k)
    study::draw_text(img, kLeft, notes_y + static_cast<int>(k) * 14, upper(sc.notes[k]).c_str(), kNote);
  return img;
}

uint32_t lerp_colour(uint32_t a, uint32_t b, double f) {
  uint32_t out = 0;
  for (int sh : {16, 8, 0}) {
    const double ca = (a >> sh) & 0xFF, cb = (b >> sh) & 0xFF;
    out |= static_cast<uint32_t>(std::lround(ca + (cb - ca) * f)) << sh;
  }
  return out;
}

// Red (0) through yellow (0.5) to green (1).
uint32_t heat(double f) {
  f = std::clamp(f, 0.0, 1.0);
  return f < 0.5 ? lerp_colour(0xD73027, 0xFEE08B, f / 0.5) : lerp_colour(0xFEE08B, 0x1A9850, (f - 0.5) / 0.5);
}

bool dark(uint32_t c) {
  const double lum = 0.299 * ((c >> 16) & 0xFF) + 0.587 * ((c >> 8) & 0xFF) + 0.114 * (c & 0xFF);
  return lum < 128;
}

}  // namespace plots_detail
}  // namespace

using namespace plots_detail;

uint32_t method_colour(Method m) noexcept {
  switch (m) {
    case Method::identity: return 0x8C8C8C;     // grey: the reference
    case Method::cpd_rigid: return 0xE69F00;    // orange
    case Method::cpd_affine: return 0xCC79A7;   // pink
    case Method::cpd: return 0xD55E00;          // vermilion
    case Method::rigid: return 0x56B4E9;        // sky blue
    case Method::surface: return 0x009E73;      // green
    case Method::partial_cpd: return 0x0072B2;  // blue
    case Method::nicp: return 0x6A3D9A;         // purple
  }
  return 0x000000;
}

study::RgbImage plot_in_region(std::span<const CaseResult> results, const BenchOptions& options) {
  Scatter sc;
  sc.title = "Vertex error in the scanned region, per case";
  sc.subtitle = "E_IN: RMS of T(V) - D(V) over the a-priori vertices within " +
                plot_fmt("%.0f", options.case_options.region_margin * 1e3) + " mm of the region, against the truth";
  sc.y_label = "E_IN (MM)";
  sc.lo = 0.05;
  sc.hi = 50;
  sc.ticks = {0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50};
  sc.reference = options.rule.max_in * 1e3;
  sc.reference_label = "SUCCESS: E_IN UP TO " + tick_label(options.rule.max_in * 1e3) + " MM";
  sc.value = [](const CaseResult& r) -> std::optional<double> { return r.judgement.after.in.rms * 1e3; };
  sc.median_unit = " MM";
  sc.notes = {"Dashed lines: each method's median. Identity: the a-priori model, not registered.",
              std::to_string(results.size()) + " registrations, seed " + std::to_string(options.seed) + "."};
  return draw_scatter(results, options, sc);
}

study::RgbImage plot_outside(std::span<const CaseResult> results, const BenchOptions& options) {
  int small = 0, cases = 0;
  for (const CaseResult& r : results) {
    if (r.method != options.methods.front()) continue;
    ++cases;
    small += r.judgement.before.out.rms < kRatioFloor;
  }
  Scatter sc;
  sc.title = "Outside the scanned region, against the a-priori model";
  sc.subtitle = "E_OUT / E0_OUT per case: above 1 the registration made the unscanned part worse";
  sc.y_label = "E_OUT / E0_OUT";
  sc.lo = 0.1;
  sc.hi = 100;
  sc.ticks = {0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100};
  sc.reference = Goals{}.outside_ratio;
  sc.reference_label = "GOAL: AT MOST " + tick_label(Goals{}.outside_ratio);
  sc.with_identity = false;  // 1 by definition
  sc.value = [](const CaseResult& r) -> std::optional<double> {
    if (r.judgement.before.out.rms < kRatioFloor) return std::nullopt;
    return r.judgement.out_ratio;
  };
  sc.notes = {"Dashed lines: each method's median. Not drawn: the identity (1 by definition),",
              "and " + std::to_string(small) + " of " + std::to_string(cases) + " cases with e0_out under " +
                  tick_label(kRatioFloor * 1e3) + " mm (the table gives their absolute excess).",
              std::to_string(results.size()) + " registrations, seed " + std::to_string(options.seed) + "."};
  return draw_scatter(results, options, sc);
}

study::RgbImage plot_success(std::span<const CaseResult> results, const BenchOptions& options) {
  const std::vector<Method> methods = methods_present(results, options, true);
  struct Row {
    std::string label;
    std::optional<Family> family;
  };
  std::vector<Row> rows;
  for (Family f : kFamilies)
    if (std::any_of(results.begin(), results.end(), [&](const CaseResult& r) { return r.spec.family == f; }))
      rows.push_back({upper(name(f)), f});
  rows.push_back({"ALL FAMILIES", std::nullopt});

  int cell_w = 112;
  for (Method m : methods) cell_w = std::max(cell_w, study::text_width(upper(name(m))) + 16);
  constexpr int kCellH = 44, kLabelW = 150, kHeaderH = 26;
  const int top = kMargin + 24 + 18;
  const int table_w = kLabelW + cell_w * static_cast<int>(methods.size());
  const int w = std::max(kMargin + table_w + kMargin, 640);
  const int bar_y = top + kHeaderH + kCellH * static_cast<int>(rows.size()) + 18;
  const int h = bar_y + 14 + 16 + 30 + kMargin;
  RgbImage img(w, h, kBackground);
  study::draw_text(img, kMargin, kMargin, "SUCCESS PER FAMILY AND METHOD", kText, 3);
  const std::string sub = "SUCCESS: E_IN UP TO " + tick_label(options.rule.max_in * 1e3) +
                          " MM AND E_OUT UP TO E0_OUT + " + tick_label(options.rule.outside_tolerance * 1e3) +
                          " MM. GOAL: " + plot_fmt("%.0f", Goals{}.success_rate * 100) + " %";
  study::draw_text(img, kMargin, kMargin + 22, sub.c_str(), kNote, 2);

  const int x0 = kMargin;
  for (size_t j = 0; j < methods.size(); ++j) {
    const std::string s = upper(name(methods[j]));
    const int cx = x0 + kLabelW + static_cast<int>(j) * cell_w + cell_w / 2;
    study::draw_text(img, cx - study::text_width(s) / 2, top + 8, s.c_str(), kText);
    study::fill_rect(img, cx - cell_w / 2 + 4, top + kHeaderH - 5, cell_w - 8, 3, method_colour(methods[j]));
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const int y = top + kHeaderH + static_cast<int>(i) * kCellH;
    study::draw_text(img, x0 + 4, y + kCellH / 2 - 5, rows[i].label.c_str(), kText);
    for (size_t j = 0; j < methods.size(); ++j) {
      int ok = 0, n = 0;
      for (const CaseResult& r : results) {
        if (r.method != methods[j] || (rows[i].family && r.spec.family != *rows[i].family)) continue;
        ++n;
        ok += r.judgement.success;
      }
      const int x = x0 + kLabelW + static_cast<int>(j) * cell_w;
      const double rate = n > 0 ? static_cast<double>(ok) / n : 0;
      const uint32_t fill = n > 0 ? heat(rate) : 0xF0F0F0;
      study::fill_rect(img, x, y, cell_w, kCellH, fill);
      const uint32_t ink = dark(fill) ? 0xFFFFFF : kText;
      const std::string count = std::to_string(ok) + "/" + std::to_string(n);
      const std::string pct = n > 0 ? plot_fmt("%.0f %%", 100 * rate) : std::string("-");
      study::draw_text(img, x + cell_w / 2 - study::text_width(count) / 2, y + 7, count.c_str(), ink);
      study::draw_text(img, x + cell_w / 2 - study::text_width(pct) / 2, y + 24, pct.c_str(), ink);
    }
  }
  // The grid over the cells, and a heavier rule above the all-families row.
  const int grid_top = top + kHeaderH, grid_h = kCellH * static_cast<int>(rows.size());
  for (size_t i = 0; i <= rows.size(); ++i)
    study::fill_rect(img, x0, grid_top + static_cast<int>(i) * kCellH, table_w, i + 1 == rows.size() ? 2 : 1,
                     kFrame);
  for (size_t j = 0; j <= methods.size(); ++j)
    study::fill_rect(img, x0 + kLabelW + static_cast<int>(j) * cell_w, grid_top, 1, grid_h, kFrame);
  study::fill_rect(img, x0, grid_top, 1, grid_h, kFrame);

  // The colour scale.
  const int bar_w = std::min(300, w - 2 * kMargin - 160);
  study::draw_text(img, x0, bar_y + 2, "SUCCESS RATE", kText);
  const int bx = x0 + 110;
  for (int k = 0; k < bar_w; ++k) study::fill_rect(img, bx + k, bar_y, 1, 14, heat(static_cast<double>(k) / (bar_w - 1)));
  study::frame_rect(img, bx, bar_y, bar_w, 14, kFrame);
  for (int pct : {0, 50, 100}) {
    const int tx = bx + (bar_w - 1) * pct / 100;
    study::fill_rect(img, tx, bar_y + 14, 1, 4, kFrame);
    const std::string s = std::to_string(pct) + " %";
    study::draw_text(img, tx - study::text_width(s) / 2, bar_y + 20, s.c_str(), kText);
  }
  const std::string note = std::to_string(results.size()) + " REGISTRATIONS, SEED " + std::to_string(options.seed) +
                           ". CELLS: SUCCESSES / CASES.";
  study::draw_text(img, x0, bar_y + 40, note.c_str(), kNote);
  return img;
}

bool write_plots(const std::filesystem::path& dir, std::span<const CaseResult> results, const BenchOptions& options,
                 std::string* error, std::vector<std::filesystem::path>* written) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    if (error) *error = "cannot create the plot directory '" + dir.string() + "': " + ec.message();
    return false;
  }
  if (options.methods.empty()) {
    if (error) *error = "no method to plot";
    return false;
  }
  const study::RgbImage images[] = {plot_in_region(results, options), plot_outside(results, options),
                                    plot_success(results, options)};
  for (size_t k = 0; k < std::size(images); ++k) {
    const std::filesystem::path p = dir / kPlotFiles[k];
    if (!study::write_png(p, images[k], error)) return false;
    if (written) written->push_back(p);
  }
  return true;
}

}  // namespace vfix::regbench
