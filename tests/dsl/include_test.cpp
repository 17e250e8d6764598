// Includes: paths relative to the including file, diamonds included once,
// cycles and unreadable files reported at the include; the files read; the
// plugin directories found without compiling.
#include <gtest/gtest.h>

#include "scene/scene_spec.hpp"
#include "support.hpp"

namespace vfix::dsl {
namespace {

using test::TempDir;

constexpr const char* kScene = "device master = sim_master()\nmode m = position_following()\n";

TEST(Include, ADiamondIsIncludedOnce) {
  TempDir dir;
  dir.write("main.vfx", std::string("include \"left/l.vfx\"\ninclude \"right.vfx\"\n") + kScene +
                            "mode n = position_following(fixtures: surface_following(base))\n");
  dir.write("left/l.vfx", "include \"../shared/base.vfx\"\n");
  dir.write("right.vfx", "include \"shared/base.vfx\"\n");
  // Included twice, it would define `base` twice.
  dir.write("shared/base.vfx", "model base = mesh(\"base.stl\", units: mm)\n");
  dir.write("shared/base.stl", "");  // mesh() files must exist; it is not read
  const CompileResult r = compile_file(dir.path() / "main.vfx", test::bundled_plugins());
  ASSERT_TRUE(r.ok()) << r.render();
  const SceneSpec& s = *r.spec;
  ASSERT_EQ(s.sources.size(), 4u);
  EXPECT_EQ(s.sources[0], dir.path() / "main.vfx");
  EXPECT_EQ(s.sources[1], dir.path() / "left/l.vfx");
  EXPECT_EQ(s.sources[2], dir.path() / "shared/base.vfx");
  EXPECT_EQ(s.sources[3], dir.path() / "right.vfx");
  ASSERT_EQ(s.surfaces.size(), 1u);
  // Paths in an included file are relative to it.
  EXPECT_EQ(s.surfaces[0].source.path, dir.path() / "shared/base.stl");
  EXPECT_EQ(s.surfaces[0].origin.file,
            (dir.path() / "left/../shared/base.vfx").lexically_normal().string());
}

TEST(Include, MessagesNameIncludesRelativeToTheScriptAsGiven) {
  TempDir dir;
  dir.write("a/main.vfx", std::string("include \"../b/inc.vfx\"\n") + kScene);
  dir.write("b/inc.vfx", "let x = nope\n");
  test::ScopedCwd cwd(dir.path());
  const CompileResult r = compile_file("a/main.vfx", test::bundled_plugins());
  ASSERT_EQ(r.diagnostics.size(), 1u) << r.render();
  EXPECT_EQ(r.diagnostics[0].file, "b/inc.vfx");
  EXPECT_EQ(r.diagnostics[0].line, 1u);
}

TEST(Include, ASelfIncludeIsACycle) {
  TempDir dir;
  dir.write("self.vfx", std::string("include \"./self.vfx\"\n") + kScene);
  test::ScopedCwd cwd(dir.path());
  const CompileResult r = compile_file("self.vfx", test::bundled_plugins());
  ASSERT_EQ(r.error_count, 1u) << r.render();
  EXPECT_EQ(r.diagnostics[0].summary, "include cycle: self.vfx -> self.vfx");
}

TEST(Include, ASymlinkCannotHideACycle) {
  TempDir dir;
  dir.write("a.vfx", std::string("include \"link.vfx\"\n") + kScene);
  std::filesystem::create_symlink(dir.path() / "a.vfx", dir.path() / "link.vfx");
  test::ScopedCwd cwd(dir.path());
  const CompileResult r = compile_file("a.vfx", test::bundled_plugins());
  ASSERT_EQ(r.error_count, 1u) << r.render();
  EXPECT_EQ(r.diagnostics[0].summary, "include cycle: a.vfx -> link.vfx");
}

TEST(Include, AnUnreadableScript) {
  const CompileResult r = compile_file("/nonexistent/x.vfx", test::bundled_plugins());
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.render(),
            "/nonexistent/x.vfx: error: cannot read '/nonexistent/x.vfx': No such file or "
            "directory\n1 error\n");
}

TEST(Include, IncludesOfDevicesAreRefused) {
  TempDir dir;
  dir.write("main.vfx", std::string("include \"/dev/zero\"\n") + kScene);
  const CompileResult r = compile_file(dir.path() / "main.vfx", test::bundled_plugins());
  ASSERT_EQ(r.error_count, 1u) << r.render();
  EXPECT_EQ(r.diagnostics[0].summary, "cannot read '/dev/zero': it is a character device, not a regular file");
}

TEST(Include, CompileTextReadsIncludesFromDisk) {
  TempDir dir;
  dir.write("inc.vfx", kScene);
  const CompileResult r =
      compile_text("include \"inc.vfx\"\n", dir.path() / "virtual.vfx", test::bundled_plugins());
  ASSERT_TRUE(r.ok()) << r.render();
  ASSERT_EQ(r.spec->sources.size(), 2u);
  EXPECT_EQ(r.spec->sources[0], dir.path() / "virtual.vfx");
  EXPECT_EQ(r.spec->sources[1], dir.path() / "inc.vfx");
}

TEST(Include, NeededPluginDirsFollowIncludes) {
  TempDir dir;
  dir.write("main.vfx",
            "plugins \"p1\"\ninclude \"sub/inc.vfx\"\nplugins \"p1\"\n"
            "this is not checked (\n");
  dir.write("sub/inc.vfx", "plugins \"../p2\"\nplugins \"/opt/p3\"\ninclude \"missing.vfx\"\n");
  const std::vector<std::filesystem::path> dirs = needed_plugin_dirs(dir.path() / "main.vfx");
  EXPECT_EQ(dirs,
            (std::vector<std::filesystem::path>{dir.path() / "p1", dir.path() / "p2", "/opt/p3"}));
  EXPECT_TRUE(needed_plugin_dirs(dir.path() / "nope.vfx").empty());
}

TEST(Include, PluginDirsAreAbsolute) {
  TempDir dir;
  dir.write("main.vfx", std::string("plugins \"./x/../plugins\"\n") + kScene);
  test::ScopedCwd cwd(dir.path());
  const CompileResult r = compile_file("main.vfx", test::bundled_plugins());
  ASSERT_TRUE(r.ok()) << r.render();
  ASSERT_EQ(r.spec->plugin_dirs.size(), 1u);
  EXPECT_EQ(r.spec->plugin_dirs[0], dir.path() / "plugins");
  EXPECT_EQ(needed_plugin_dirs("main.vfx"), r.spec->plugin_dirs);
}

}  // namespace
}  // namespace vfix::dsl
