// The PNG encoder (cli/png_writer.hpp), checked by decoding what it wrote
// with a reader of its own (stored deflate blocks only) and against the
// published check values of CRC-32 and Adler-32; and the plot's image.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "cli/png_writer.hpp"
#include "cli/register_plot.hpp"

namespace {

using vfix::cli::RgbImage;

uint32_t be32(const std::string& s, std::size_t at) {
  uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<uint8_t>(s[at + i]);
  return v;
}

struct Decoded {
  uint32_t width = 0, height = 0;
  std::string raw;  // scanlines with their filter bytes
};

// Walks the chunks (checking each CRC), then the zlib stream of IDAT.
Decoded decode(const std::string& png) {
  Decoded d;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::string idat;
  std::size_t pos = 8;
  std::vector<std::string> types;
  while (pos + 12 <= png.size()) {
    const uint32_t len = be32(png, pos);
    const std::string type = png.substr(pos + 4, 4);
    types.push_back(type);
    const auto* p = reinterpret_cast<const uint8_t*>(png.data() + pos + 4);
    EXPECT_EQ(vfix::cli::crc32(p, len + 4), be32(png, pos + 8 + len)) << type;
    if (type == "IHDR") {
      d.width = be32(png, pos + 8);
      d.height = be32(png, pos + 12);
      EXPECT_EQ(png.substr(pos + 16, 5), std::string("\x08\x02\x00\x00\x00", 5));
    }
    if (type == "IDAT") idat += png.substr(pos + 8, len);
    pos += 12 + len;
  }
  EXPECT_EQ(pos, png.size());
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  EXPECT_EQ((static_cast<uint8_t>(idat[0]) * 256 + static_cast<uint8_t>(idat[1])) % 31, 0);
  std::size_t z = 2;
  bool last = false;
  while (!last && z + 5 <= idat.size()) {
    last = (idat[z] & 1) != 0;
    EXPECT_EQ(idat[z] & 6, 0) << "stored blocks only";
    const uint32_t len = static_cast<uint8_t>(idat[z + 1]) | (static_cast<uint8_t>(idat[z + 2]) << 8);
    const uint32_t nlen = static_cast<uint8_t>(idat[z + 3]) | (static_cast<uint8_t>(idat[z + 4]) << 8);
    EXPECT_EQ(len ^ 0xFFFFU, nlen);
    d.raw += idat.substr(z + 5, len);
    z += 5 + len;
  }
  EXPECT_TRUE(last);
  EXPECT_EQ(z + 4, idat.size());
  EXPECT_EQ(vfix::cli::adler32(reinterpret_cast<const uint8_t*>(d.raw.data()), d.raw.size()),
            be32(idat, z));
  return d;
}

TEST(PngWriter, ChecksumsMatchTheirPublishedCheckValues) {
  const char* digits = "123456789";
  EXPECT_EQ(vfix::cli::crc32(reinterpret_cast<const uint8_t*>(digits), 9), 0xCBF43926U);
  const char* wiki = "Wikipedia";
  EXPECT_EQ(vfix::cli::adler32(reinterpret_cast<const uint8_t*>(wiki), 9), 0x11E60398U);
  EXPECT_EQ(vfix::cli::adler32(nullptr, 0), 1U);
}

TEST(PngWriter, DecodesBackToThePixelsWritten) {
  RgbImage img(3, 2, 0x102030);
  img.set(1, 0, 0xFF0000);
  img.set(2, 1, 0x00FF7F);
  img.set(-1, 5, 0xFFFFFF);  // outside: ignored
  const Decoded d = decode(vfix::cli::encode_png(img));
  EXPECT_EQ(d.width, 3U);
  EXPECT_EQ(d.height, 2U);
  ASSERT_EQ(d.raw.size(), 2U * (1 + 9));
  EXPECT_EQ(d.raw[0], '\0');
  EXPECT_EQ(d.raw.substr(1, 9), std::string("\x10\x20\x30\xFF\x00\x00\x10\x20\x30", 9));
  EXPECT_EQ(d.raw.substr(11, 9), std::string("\x10\x20\x30\x10\x20\x30\x00\xFF\x7F", 9));
  EXPECT_EQ(img.at(2, 1), 0x00FF7FU);
}

TEST(PngWriter, SplitsLargeImagesIntoSeveralStoredBlocks) {
  RgbImage img(300, 200, 0xABCDEF);  // 180200 bytes of scanlines: three blocks
  for (int i = 0; i < 200; ++i) img.set(i, i, static_cast<uint32_t>(i));
  const Decoded d = decode(vfix::cli::encode_png(img));
  ASSERT_EQ(d.raw.size(), 200U * 901);
  for (int i = 0; i < 200; ++i)
    EXPECT_EQ(static_cast<uint8_t>(d.raw[static_cast<std::size_t>(i) * 901 + 1 + 3 * static_cast<std::size_t>(i) + 2]), i);
}

TEST(PngWriter, RefusesAnEmptyImage) {
  EXPECT_TRUE(vfix::cli::encode_png(RgbImage()).empty());
  std::string why;
  EXPECT_FALSE(vfix::cli::write_png(::testing::TempDir() + "/empty.png", RgbImage(), &why));
  EXPECT_NE(why.find("empty.png"), std::string::npos) << why;
}

TEST(RegisterPlot, DrawsBothSetsAndSurvivesDegenerateInput) {
  std::vector<Eigen::Vector3d> fixed, moving;
  for (int i = 0; i < 50; ++i) {
    fixed.emplace_back(i, 0.5 * i, 0.1 * (i % 5));
    moving.emplace_back(i + 5.0, 0.5 * i, 0);
  }
  const RgbImage img = vfix::cli::plot_registration(fixed, moving, fixed, 200);
  std::size_t blue = 0, orange = 0, green = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint32_t c = img.at(x, y);
      blue += c == vfix::cli::RegisterPlotColours::fixed;
      orange += c == vfix::cli::RegisterPlotColours::moving;
      green += c == vfix::cli::RegisterPlotColours::both;
    }
  EXPECT_GT(blue, 100U);
  EXPECT_GT(orange, 100U);
  EXPECT_GT(green, 100U);  // after: moving on fixed
  decode(vfix::cli::encode_png(img));
  // One point, no points, all at one place: a picture, not a crash.
  EXPECT_GT(vfix::cli::plot_registration({}, {}, {}).width, 0);
  EXPECT_GT(vfix::cli::plot_registration({Eigen::Vector3d::Ones()}, {Eigen::Vector3d::Ones()}, {}).width, 0);
}

}  // namespace
