// `vfix run --record` records both sides in one bag, and `vfix plot` draws
// it: two seconds of the demo (scripts/demo.vfx) under simulated time, its
// bag read by both readers, then plotted; and the refusals (a bag without
// the master side, a script that is gone) and a bag without models.
#include <gtest/gtest.h>

#include <png.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "record/bag_reader.hpp"
#include "record/bag_writer.hpp"
#include "record/session_recorder.hpp"
#include "record/trial_bag.hpp"
#include "run_vfix.hpp"
#include "study/session_plot.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kScripts = VFIX_SCRIPTS;

class Scratch {
 public:
  Scratch() : dir_(fs::temp_directory_path() / ("vfix-plot-" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path operator/(const std::string& name) const { return dir_ / name; }

 private:
  fs::path dir_;
};

struct Png {
  unsigned width = 0, height = 0;
  std::vector<uint8_t> rgb;
  uint32_t at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + static_cast<std::size_t>(x)) * 3;
    return (uint32_t{rgb[i]} << 16) | (uint32_t{rgb[i + 1]} << 8) | rgb[i + 2];
  }
};

Png read_png(const fs::path& p) {
  Png d;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, p.c_str()) == 0) {
    ADD_FAILURE() << p << ": libpng: " << image.message;
    return d;
  }
  image.format = PNG_FORMAT_RGB;
  d.width = image.width;
  d.height = image.height;
  d.rgb.assign(PNG_IMAGE_SIZE(image), 0);
  if (png_image_finish_read(&image, nullptr, d.rgb.data(), 0, nullptr) == 0)
    ADD_FAILURE() << "libpng: " << image.message;
  png_image_free(&image);
  return d;
}

// Pixels of `colour` (any non-white one for colour 0xFFFFFFFF) inside the
// panel's frame, below its legend (whose swatches have the series' colours).
int count(const Png& png, const vfix::study::FigureBox& b, uint32_t colour, int legend_rows) {
  int n = 0;
  for (int y = b.y + 2 + 14 * legend_rows + 8; y < b.y + b.h - 2; ++y)
    for (int x = b.x + 2; x < b.x + b.w - 2; ++x) {
      const uint32_t c = png.at(x, y);
      n += colour == 0xFFFFFFFFu ? c != 0xFFFFFF : c == colour;
    }
  return n;
}

TEST(PlotCli, TheDemosRecordingHasBothSidesAndPlotsThem) {
  Scratch dir;
  const fs::path bag_path = dir / "demo.bag", png_path = dir / "demo.png";
  vfix::test::Result r = vfix::test::run("run " + kScripts + "/demo.vfx --sim-time --no-rt --seconds 2 --record " +
                                         bag_path.string());
  ASSERT_EQ(r.code, 0) << r.out;
  // Simulated time: both kinds wait for the writer rather than drop.
  EXPECT_NE(r.out.find("recorded 2000 ticks and 2000 exploration samples to " + bag_path.string() +
                       " (0 and 0 dropped"),
            std::string::npos)
      << r.out;

  vfix::record::BagReadError error;
  const auto explore = vfix::record::read_bag(bag_path, &error);
  ASSERT_TRUE(explore) << error.text();
  const auto trial = vfix::record::read_trial_bag(bag_path, &error);
  ASSERT_TRUE(trial) << error.text();
  EXPECT_TRUE(explore->indexed);
  ASSERT_EQ(explore->samples.size(), 2000u);
  ASSERT_EQ(trial->ticks(), 2000u);
  EXPECT_EQ(trial->fixture_labels, (std::vector<std::string>{"on_surface", "on_path"}));
  ASSERT_EQ(trial->slave_p.size(), 2000u);
  ASSERT_FALSE(trial->modes.empty());
  EXPECT_EQ(trial->modes.front().second, "follow");
  EXPECT_EQ(trial->script, fs::absolute(kScripts + "/demo.vfx").string());
  // One clock: the exploration sample of a tick is the slave of that tick.
  for (std::size_t i = 0; i < 2000; i += 97) {
    EXPECT_EQ(explore->samples[i].t, trial->t[i]) << i;
    EXPECT_EQ(explore->samples[i].tool_position_W, trial->slave_p[i]) << i;
  }

  r = vfix::test::run("plot " + bag_path.string() + " --out " + png_path.string() + " --width 900 --height 600");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("wrote " + png_path.string() + " (900 x 600): 2000 ticks, 2 fixture(s), models from "),
            std::string::npos)
      << r.out;
  const Png png = read_png(png_path);
  ASSERT_EQ(png.width, 900u);
  ASSERT_EQ(png.height, 600u);
  const auto l = vfix::study::session_figure_layout(900, 600);
  // Force: the master (black), on_surface (orange), on_path (green).
  EXPECT_GT(count(png, l.force, 0x000000, 4), 300);
  EXPECT_GT(count(png, l.force, 0xFF7F0E, 4), 100);
  EXPECT_GT(count(png, l.force, 0x2CA02C, 4), 100);
  // Distance: to the surface (blue), to the path (red).
  EXPECT_GT(count(png, l.distance, 0x1F77B4, 2), 300);
  EXPECT_GT(count(png, l.distance, 0xD62728, 2), 300);
  // Path: the target curve (black, thick), the master tool (blue), the slave (orange).
  EXPECT_GT(count(png, l.path, 0x000000, 3), 300);
  EXPECT_GT(count(png, l.path, 0x1F77B4, 3), 30);
  EXPECT_GT(count(png, l.path, 0xFF7F0E, 3), 30);
}

TEST(PlotCli, RefusesWhatItCannotPlotSayingWhy) {
  Scratch dir;
  std::string error;
  // An exploration bag alone (what --record wrote before it had the master side).
  {
    vfix::record::BagWriter w;
    ASSERT_TRUE(w.open(dir / "explore.bag", &error)) << error;
    vfix::record::ExplorationSample s;
    for (int i = 0; i < 10; ++i) {
      s.t = 0.001 * i;
      ASSERT_TRUE(w.add(s, &error)) << error;
    }
    ASSERT_TRUE(w.close(&error)) << error;
  }
  vfix::test::Result r = vfix::test::run("plot " + (dir / "explore.bag").string() + " --out " +
                                         (dir / "x.png").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("explore.bag: no /vfix/master/measured_cp messages"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "x.png"));

  // (A bag that is not a regular file, and --out a FIFO or a directory:
  // cli_special_files_test. Each vfix here is ~0.8 s under ASan.)

  // A session bag whose script is gone, then one that names none.
  for (const char* script : {"/nonexistent/gone.vfx", ""}) {
    vfix::record::SessionBagWriter w;
    vfix::record::TrialLayout layout;
    layout.script = script;
    ASSERT_TRUE(w.open(dir / "s.bag", layout, &error)) << error;
    vfix::record::TrialSample s;
    for (int i = 0; i < 10; ++i) {
      s.t = 0.001 * i;
      s.master_p = {0.001 * i, 0, 0};
      s.master_f = {0, 0, 0.1 * i};
      ASSERT_TRUE(w.add(s, &error)) << error;
    }
    ASSERT_TRUE(w.close(&error)) << error;
    r = vfix::test::run("plot " + (dir / "s.bag").string() + " --out " + (dir / "s.png").string());
    if (*script != '\0') {
      EXPECT_EQ(r.code, 1) << r.out;
      EXPECT_NE(r.out.find("was recorded from /nonexistent/gone.vfx"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("pass --script SCRIPT"), std::string::npos) << r.out;
    } else {
      // No models to measure against: the forces and the path, and a note.
      EXPECT_EQ(r.code, 0) << r.out;
      EXPECT_EQ(read_png(dir / "s.png").width, 1200u);
    }
  }
}

}  // namespace
