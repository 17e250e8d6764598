// PNG files of RGB images, encoded by libpng (its simplified write API:
// 8-bit RGB, deflate-compressed, tagged sRGB, which the plots' colours
// are). Threads: [any]; allocates.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vfix::cli {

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

}  // namespace vfix::cli
