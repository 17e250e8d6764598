// PNG files of RGB images, without zlib: the image data go into deflate
// "stored" (uncompressed) blocks, so the encoder is a few dozen lines of
// CRC-32 and Adler-32 instead of a dependency. Plots are small (a few
// hundred kB at most), which is all the size the lack of compression costs.
// Threads: [any]; allocates.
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

// CRC-32 (ISO 3309, as PNG chunks use) and Adler-32 (zlib), exposed for
// the tests.
uint32_t crc32(const uint8_t* data, std::size_t n, uint32_t crc = 0);
uint32_t adler32(const uint8_t* data, std::size_t n, uint32_t adler = 1);

// The bytes of a PNG (8-bit RGB, no interlace). Empty for an empty or
// inconsistent image.
std::string encode_png(const RgbImage& image);

// False and a sentence naming the file in `error`.
bool write_png(const std::filesystem::path& path, const RgbImage& image, std::string* error);

}  // namespace vfix::cli
