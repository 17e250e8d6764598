#include "cli/png_writer.hpp"

#include <png.h>

#include <cerrno>
#include <cstring>

#include "core/regular_file.hpp"

namespace vfix::cli {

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

}  // namespace vfix::cli
