// The error-message golden suite: every tests/dsl/errors/NAME.vfx compiles
// to exactly tests/dsl/errors/NAME.expected (CompileResult::render()), one
// ctest per case. Run with VFIX_DSL_REGENERATE=1 to write the .expected
// files from the compiler instead (then review the diff).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "support.hpp"

namespace vfix::dsl {
namespace {

std::filesystem::path errors_dir() { return test::source_dir() / "tests/dsl/errors"; }

std::vector<std::string> cases() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(errors_dir()))
    if (e.path().extension() == ".vfx") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Errors : public testing::TestWithParam<std::string> {};

TEST_P(Errors, RenderExactly) {
  const std::string name = GetParam();
  // Messages name the script as given: run from its directory.
  test::ScopedCwd cwd(errors_dir());
  const CompileResult r = compile_file(name + ".vfx", test::bundled_plugins());
  const std::string got = r.render();
  const std::filesystem::path expected = errors_dir() / (name + ".expected");
  if (const char* regen = std::getenv("VFIX_DSL_REGENERATE"); regen != nullptr && *regen == '1') {
    test::write_file(expected, got);
    GTEST_SKIP() << "wrote " << expected;
  }
  ASSERT_TRUE(std::filesystem::exists(expected)) << "no " << expected << "; this compiles to:\n"
                                                 << got;
  EXPECT_EQ(got, test::read_file(expected));
  // A case is about errors (or, for unused.vfx, warnings): never silent.
  EXPECT_FALSE(r.diagnostics.empty());
}

INSTANTIATE_TEST_SUITE_P(Golden, Errors, testing::ValuesIn(cases()),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
}  // namespace vfix::dsl
