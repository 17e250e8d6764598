// vfix's own raster pictures: an RGB image, its PNG encoding by libpng
// (its simplified write API: 8-bit RGB, deflate-compressed, tagged sRGB,
// which the plots' colours are), a 3x5 pixel font, and the few drawing
// primitives the plots need (rectangles, thick and dashed lines, markers,
// error bars), so that no plotting library or font is needed. Moved here
// from engine/cli so that the study's figures (below cli) and `vfix
// register --plot` draw with the same code.
// Threads: [any]; allocates.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vfix::study {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row-major, top row first, 3 bytes a pixel

  RgbImage() = default;
  RgbImage(int w, int h, uint32_t fill_rgb);  // 0xRRGGBB
  // Out-of-range pixels are ignored: callers draw dots near the border.
  void set(int x, int y, uint32_t rgb_colour);
  uint32_t at(int x, int y) const;  // 0xRRGGBB; 0 outside
};

// The bytes of a PNG (8-bit RGB, no interlace). Empty for an empty or
// inconsistent image, and when libpng refuses it (`error`, when given,
// then says why).
std::string encode_png(const RgbImage& image, std::string* error = nullptr);

// False and a sentence naming the file in `error`.
bool write_png(const std::filesystem::path& path, const RgbImage& image, std::string* error);

// Draws `text` (A-Z, 0-9, space and . - : / ( ) , + % = _ > '; lower case as
// upper) with its top-left at (x, y), each font pixel `scale` image pixels;
// other characters are blanks. Each character advances 4 * scale pixels.
void draw_text(RgbImage& img, int x, int y, const char* text, uint32_t colour, int scale = 2);
inline int text_width(const std::string& text, int scale = 2) {
  return static_cast<int>(text.size()) * 4 * scale - scale;
}

void fill_rect(RgbImage& img, int x0, int y0, int w, int h, uint32_t colour);
void frame_rect(RgbImage& img, int x0, int y0, int w, int h, uint32_t colour);

// A line from (x0, y0) to (x1, y1) (Bresenham), `thickness` pixels wide
// (a square brush); dashed: `dash` pixels on, `dash` off (0: solid).
void draw_line(RgbImage& img, double x0, double y0, double x1, double y1, uint32_t colour,
               int thickness = 1, int dash = 0);

enum class Marker { dot, disc, circle, square, diamond };
// Centred at (x, y), `radius` pixels; `circle` is hollow (a 2-pixel ring).
void draw_marker(RgbImage& img, double x, double y, Marker marker, int radius, uint32_t colour);

// A vertical error bar from y_lo to y_hi at x, with caps `cap` wide.
void draw_error_bar(RgbImage& img, double x, double y_lo, double y_hi, uint32_t colour, int thickness = 1,
                    int cap = 6);

// Axis ticks: a "nice" step (1, 2 or 5 times a power of ten) giving about
// `want` ticks over `span`; the decimals a step's labels need; a label.
double tick_step(double span, int want);
int tick_decimals(double step);
std::string tick_text(double v, int decimals);

}  // namespace vfix::study
