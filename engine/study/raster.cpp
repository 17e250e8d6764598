#include "study/raster.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/regular_file.hpp"

namespace vfix::study {

RgbImage::RgbImage(int w, int h, uint32_t fill_rgb)
    : width(w > 0 ? w : 0), height(h > 0 ? h : 0),
      rgb(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = static_cast<uint8_t>(fill_rgb >> 16);
    rgb[i + 1] = static_cast<uint8_t>(fill_rgb >> 8);
    rgb[i + 2] = static_cast<uint8_t>(fill_rgb);
  }
}

void RgbImage::set(int x, int y, uint32_t c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 3;
  rgb[i] = static_cast<uint8_t>(c >> 16);
  rgb[i + 1] = static_cast<uint8_t>(c >> 8);
  rgb[i + 2] = static_cast<uint8_t>(c);
}

uint32_t RgbImage::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) return 0;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) * 3;
  return (uint32_t{rgb[i]} << 16) | (uint32_t{rgb[i + 1]} << 8) | rgb[i + 2];
}

std::string encode_png(const RgbImage& img, std::string* error) {
  const auto fail = [&](const char* why) {
    if (error != nullptr) *error = why;
    return std::string();
  };
  const std::size_t w = static_cast<std::size_t>(img.width), h = static_cast<std::size_t>(img.height);
  if (w == 0 || h == 0 || img.rgb.size() != w * h * 3) return fail("empty or inconsistent image");
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(w);
  png.height = static_cast<png_uint_32>(h);
  png.format = PNG_FORMAT_RGB;
  // The most the stream can take (libpng's bound, uncompressed data plus
  // the framing), so that one pass writes it; trimmed to what it took.
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(png);
  std::string out(size, '\0');
  if (png_image_write_to_memory(&png, out.data(), &size, 0, img.rgb.data(), 0, nullptr) == 0) {
    std::string why = std::string("libpng: ") + png.message;
    png_image_free(&png);
    if (error != nullptr) *error = why;
    return {};
  }
  out.resize(size);
  return out;
}

bool write_png(const std::filesystem::path& path, const RgbImage& image, std::string* error) {
  const auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = path.string() + ": " + m;
    return false;
  };
  std::string why;
  const std::string bytes = encode_png(image, &why);
  if (bytes.empty()) return fail(why);
  // An existing FIFO or device is refused, not opened (it could block).
  FileError fe;
  const FileDescriptor out = open_output_file(path, &fe);
  if (!out || !write_all(out.get(), bytes.data(), bytes.size(), &fe)) return fail(fe.message);
  return true;
}

namespace {

// 3x5 glyphs, one row a byte, the high of three bits on the left.
struct Glyph {
  char c;
  std::array<uint8_t, 5> rows;
};
constexpr std::array<Glyph, 50> kFont{{
    {'A', {2, 5, 7, 5, 5}}, {'B', {6, 5, 6, 5, 6}}, {'C', {3, 4, 4, 4, 3}}, {'D', {6, 5, 5, 5, 6}},
    {'E', {7, 4, 6, 4, 7}}, {'F', {7, 4, 6, 4, 4}}, {'G', {3, 4, 5, 5, 3}}, {'H', {5, 5, 7, 5, 5}},
    {'I', {7, 2, 2, 2, 7}}, {'J', {1, 1, 1, 5, 2}}, {'K', {5, 5, 6, 5, 5}}, {'L', {4, 4, 4, 4, 7}},
    {'M', {5, 7, 7, 5, 5}}, {'N', {6, 5, 5, 5, 5}}, {'O', {2, 5, 5, 5, 2}}, {'P', {6, 5, 6, 4, 4}},
    {'Q', {2, 5, 5, 6, 3}}, {'R', {6, 5, 6, 5, 5}}, {'S', {3, 4, 2, 1, 6}}, {'T', {7, 2, 2, 2, 2}},
    {'U', {5, 5, 5, 5, 7}}, {'V', {5, 5, 5, 5, 2}}, {'W', {5, 5, 7, 7, 5}}, {'X', {5, 5, 2, 5, 5}},
    {'Y', {5, 5, 2, 2, 2}}, {'Z', {7, 1, 2, 4, 7}}, {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}},
    {'2', {6, 1, 2, 4, 7}}, {'3', {6, 1, 2, 1, 6}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 6, 1, 6}},
    {'6', {3, 4, 7, 5, 7}}, {'7', {7, 1, 1, 2, 2}}, {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 6}},
    {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}}, {' ', {0, 0, 0, 0, 0}}, {':', {0, 2, 0, 2, 0}},
    {'/', {1, 1, 2, 4, 4}}, {'(', {1, 2, 2, 2, 1}}, {')', {4, 2, 2, 2, 4}}, {',', {0, 0, 0, 2, 4}},
    {'+', {0, 2, 7, 2, 0}}, {'%', {5, 1, 2, 4, 5}}, {'=', {0, 7, 0, 7, 0}}, {'_', {0, 0, 0, 0, 7}},
    {'>', {4, 2, 1, 2, 4}}, {'\'', {2, 2, 0, 0, 0}},
}};

void brush(RgbImage& img, int x, int y, int thickness, uint32_t c) {
  const int lo = -(thickness - 1) / 2;
  for (int dy = lo; dy < lo + thickness; ++dy)
    for (int dx = lo; dx < lo + thickness; ++dx) img.set(x + dx, y + dy, c);
}

int px(double v) {
  // Far outside the image is clamped, so that a wild value cannot make a
  // line of billions of steps.
  return static_cast<int>(std::lround(std::clamp(v, -1e5, 1e5)));
}

}  // namespace

void fill_rect(RgbImage& img, int x0, int y0, int w, int h, uint32_t c) {
  for (int y = std::max(y0, 0); y < std::min(y0 + h, img.height); ++y)
    for (int x = std::max(x0, 0); x < std::min(x0 + w, img.width); ++x) img.set(x, y, c);
}

void frame_rect(RgbImage& img, int x0, int y0, int w, int h, uint32_t c) {
  fill_rect(img, x0, y0, w, 1, c);
  fill_rect(img, x0, y0 + h - 1, w, 1, c);
  fill_rect(img, x0, y0, 1, h, c);
  fill_rect(img, x0 + w - 1, y0, 1, h, c);
}

void draw_text(RgbImage& img, int x, int y, const char* text, uint32_t colour, int scale) {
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

void draw_line(RgbImage& img, double fx0, double fy0, double fx1, double fy1, uint32_t c, int thickness,
               int dash) {
  if (!std::isfinite(fx0) || !std::isfinite(fy0) || !std::isfinite(fx1) || !std::isfinite(fy1)) return;
  int x0 = px(fx0), y0 = px(fy0);
  const int x1 = px(fx1), y1 = px(fy1);
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (int step = 0;; ++step) {
    if (dash <= 0 || (step / dash) % 2 == 0) brush(img, x0, y0, thickness, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void draw_marker(RgbImage& img, double fx, double fy, Marker m, int r, uint32_t c) {
  if (!std::isfinite(fx) || !std::isfinite(fy)) return;
  const int x = px(fx), y = px(fy);
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int d2 = dx * dx + dy * dy;
      bool on = false;
      switch (m) {
        case Marker::dot: on = std::abs(dx) <= 1 && std::abs(dy) <= 1; break;
        case Marker::disc: on = d2 <= r * r; break;
        case Marker::circle: on = d2 <= r * r && d2 >= (r - 2) * (r - 2); break;
        case Marker::square: on = true; break;
        case Marker::diamond: on = std::abs(dx) + std::abs(dy) <= r; break;
      }
      if (on) img.set(x + dx, y + dy, c);
    }
}

void draw_error_bar(RgbImage& img, double x, double y_lo, double y_hi, uint32_t c, int thickness, int cap) {
  draw_line(img, x, y_lo, x, y_hi, c, thickness);
  draw_line(img, x - cap / 2.0, y_lo, x + cap / 2.0, y_lo, c, 1);
  draw_line(img, x - cap / 2.0, y_hi, x + cap / 2.0, y_hi, c, 1);
}

std::string tick_text(double v, int decimals) {
  if (std::fabs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0;  // no "-0" tick
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double tick_step(double span, int want) {
  if (!(span > 0) || want < 1) return 1;
  const double raw = span / want;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

int tick_decimals(double step) {
  return step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

}  // namespace vfix::study
