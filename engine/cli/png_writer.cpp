#include "cli/png_writer.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace vfix::cli {

namespace png_impl {
namespace {

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[n] = c;
  }
  return t;
}

void put_u32_be(std::string& out, uint32_t v) {
  out.push_back(static_cast<char>((v >> 24) & 0xFF));
  out.push_back(static_cast<char>((v >> 16) & 0xFF));
  out.push_back(static_cast<char>((v >> 8) & 0xFF));
  out.push_back(static_cast<char>(v & 0xFF));
}

void chunk(std::string& out, const char type[4], const std::string& data) {
  put_u32_be(out, static_cast<uint32_t>(data.size()));
  std::string body(type, 4);
  body += data;
  out += body;
  put_u32_be(out, crc32(reinterpret_cast<const uint8_t*>(body.data()), body.size()));
}

}  // namespace
}  // namespace png_impl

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

uint32_t crc32(const uint8_t* data, std::size_t n, uint32_t crc) {
  static const std::array<uint32_t, 256> table = png_impl::make_crc_table();
  uint32_t c = crc ^ 0xFFFFFFFFU;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

uint32_t adler32(const uint8_t* data, std::size_t n, uint32_t adler) {
  constexpr uint32_t kMod = 65521;
  uint32_t a = adler & 0xFFFFU, b = adler >> 16;
  while (n > 0) {
    // 5552 bytes: the most that cannot overflow b before the modulo.
    const std::size_t run = n < 5552 ? n : 5552;
    for (std::size_t i = 0; i < run; ++i) {
      a += data[i];
      b += a;
    }
    a %= kMod;
    b %= kMod;
    data += run;
    n -= run;
  }
  return (b << 16) | a;
}

std::string encode_png(const RgbImage& img) {
  using png_impl::put_u32_be;
  using png_impl::chunk;
  const std::size_t w = static_cast<std::size_t>(img.width), h = static_cast<std::size_t>(img.height);
  if (w == 0 || h == 0 || img.rgb.size() != w * h * 3) return {};
  // Scanlines, each after its filter byte (0: none).
  std::string raw;
  raw.reserve(h * (w * 3 + 1));
  for (std::size_t y = 0; y < h; ++y) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(img.rgb.data() + y * w * 3), w * 3);
  }
  // zlib stream: header (deflate, 32K window, no dictionary, check bits),
  // stored blocks of at most 65535 bytes, Adler-32 of the raw data.
  std::string z = "\x78\x01";
  std::size_t pos = 0;
  do {
    const std::size_t len = raw.size() - pos < 65535 ? raw.size() - pos : 65535;
    const bool last = pos + len == raw.size();
    z.push_back(last ? '\x01' : '\x00');
    const auto l16 = static_cast<uint16_t>(len);
    const auto n16 = static_cast<uint16_t>(~l16);
    z.push_back(static_cast<char>(l16 & 0xFF));
    z.push_back(static_cast<char>(l16 >> 8));
    z.push_back(static_cast<char>(n16 & 0xFF));
    z.push_back(static_cast<char>(n16 >> 8));
    z.append(raw, pos, len);
    pos += len;
  } while (pos < raw.size());
  put_u32_be(z, adler32(reinterpret_cast<const uint8_t*>(raw.data()), raw.size()));

  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put_u32_be(ihdr, static_cast<uint32_t>(w));
  put_u32_be(ihdr, static_cast<uint32_t>(h));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, filter 0, no interlace
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", std::string());
  return png;
}

bool write_png(const std::filesystem::path& path, const RgbImage& image, std::string* error) {
  const auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = path.string() + ": " + m;
    return false;
  };
  const std::string bytes = encode_png(image);
  if (bytes.empty()) return fail("empty or inconsistent image");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return fail(std::string("cannot create: ") + std::strerror(errno));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) return fail(std::string("cannot write: ") + std::strerror(errno));
  return true;
}

}  // namespace vfix::cli
