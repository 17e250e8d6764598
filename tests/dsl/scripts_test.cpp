// Every example script in scripts/ compiles without errors and its scene
// prepares (what `vfix check` builds: the models loaded, every instance
// created, no device opened), one ctest each.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>

#include "scene/scene_build.hpp"
#include "support.hpp"

namespace vfix::dsl {
namespace {

std::vector<std::string> scripts() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(test::source_dir() / "scripts"))
    if (e.path().extension() == ".vfx") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Scripts : public testing::TestWithParam<std::string> {};

TEST_P(Scripts, CompileAndPrepareWithoutErrors) {
  test::ScopedCwd cwd(test::source_dir());
  const CompileResult r = compile_file("scripts/" + GetParam() + ".vfx", test::bundled_plugins());
  ASSERT_TRUE(r.ok()) << r.render();
  EXPECT_EQ(r.error_count, 0u) << r.render();
  BuildError error;
  EXPECT_TRUE(prepare_scene(*r.spec, test::bundled_plugins(), nullptr, &error)) << error.message;
}

// A test's name is letters, digits and '_': "study-paper" runs as study_paper.
INSTANTIATE_TEST_SUITE_P(Examples, Scripts, testing::ValuesIn(scripts()),
                         [](const testing::TestParamInfo<std::string>& i) {
                           std::string name = i.param;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

TEST(Scripts, SharedPhantomAloneHasNoSceneButNoOtherError) {
  test::ScopedCwd cwd(test::source_dir());
  const CompileResult r = compile_file("scripts/common/phantom.vfx", test::bundled_plugins());
  ASSERT_EQ(r.error_count, 2u) << r.render();
  EXPECT_EQ(r.diagnostics.at(r.diagnostics.size() - 2).summary, "no master device");
  EXPECT_EQ(r.diagnostics.back().summary, "no mode");
}

}  // namespace
}  // namespace vfix::dsl
