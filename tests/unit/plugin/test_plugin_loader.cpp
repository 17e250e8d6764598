#include "plugin/fixture_instance.hpp"
#include "plugin/registry.hpp"
#include "plugin/search_path.hpp"

#include "support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace vfix::plugin {
namespace {

using test::broken;
using test::broken_dir;
using test::good;
using test::good_dir;
using test::TempDir;
using ::testing::ElementsAre;
using ::testing::IsEmpty;

std::vector<std::string> names(const Registry& r) {
  std::vector<std::string> out;
  for (const PluginEntry* e : r.entries()) out.emplace_back(e->desc->name);
  return out;
}

// Loads `file` alone into a fresh registry; returns its one refusal line.
std::string refusal_of(const std::filesystem::path& file) {
  Registry r;
  EXPECT_FALSE(r.load_file(file)) << file;
  EXPECT_EQ(r.refusals().size(), 1u) << file;
  EXPECT_THAT(r.entries(), IsEmpty()) << file;
  return r.refusals().empty() ? std::string() : r.refusals()[0].line();
}

std::string in(const std::filesystem::path& file, std::string_view reason) {
  return file.string() + ": " + std::string(reason);
}

TEST(Loader, GoodDirectoryLoadsCleanly) {
  Registry r;
  r.scan_directory(good_dir());
  EXPECT_THAT(r.refusals(), IsEmpty());
  // Sorted by kind (fixture before device), then name.
  EXPECT_THAT(names(r), ElementsAre("test_wall", "test_device"));

  const PluginEntry* wall = r.find(VFIX_KIND_FIXTURE, "test_wall");
  ASSERT_NE(wall, nullptr);
  EXPECT_EQ(wall->file, good("testplugin_wall.so"));
  EXPECT_EQ(wall->kind, VFIX_KIND_FIXTURE);
  EXPECT_STREQ(wall->desc->version, "1.2.3");
  ASSERT_NE(wall->api, nullptr);
  EXPECT_EQ(static_cast<const vfix_fixture_api*>(wall->api)->struct_size, sizeof(vfix_fixture_api));
  EXPECT_NE(wall->library, nullptr);

  EXPECT_EQ(r.find(VFIX_KIND_DEVICE, "test_wall"), nullptr);  // names are per kind
  EXPECT_NE(r.find(VFIX_KIND_DEVICE, "test_device"), nullptr);
  EXPECT_EQ(r.find(VFIX_KIND_FIXTURE, "nope"), nullptr);
}

TEST(Loader, SuggestsNamesOfTheSameKind) {
  Registry r;
  r.scan_directory(good_dir());
  EXPECT_THAT(r.suggest(VFIX_KIND_FIXTURE, "test_wal"), ElementsAre("test_wall"));
  EXPECT_THAT(r.suggest(VFIX_KIND_FIXTURE, "test_devise"), IsEmpty());
  EXPECT_THAT(r.suggest(VFIX_KIND_DEVICE, "test_devise"), ElementsAre("test_device"));
}

// One test per refusal, each asserting the exact line.

TEST(LoaderRefuses, ATextFileNamedSo) {
  EXPECT_EQ(refusal_of(broken("not_a_library.so")),
            in(broken("not_a_library.so"), "not a shared library (no ELF header)"));
}

TEST(LoaderRefuses, AnEmptyFile) {
  TempDir dir;
  const auto f = dir.path() / "empty.so";
  std::ofstream(f).close();
  EXPECT_EQ(refusal_of(f), in(f, "not a shared library (no ELF header)"));
}

TEST(LoaderRefuses, AnElfFileThatIsNotASharedLibrary) {
  TempDir dir;
  const auto f = dir.path() / "object.so";
  // The e_ident of a 64-bit little-endian ELF file, then e_type = ET_REL.
  const unsigned char head[18] = {0x7f, 'E', 'L', 'F', 2, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0};
  std::ofstream(f, std::ios::binary).write(reinterpret_cast<const char*>(head), sizeof head);
  EXPECT_EQ(refusal_of(f),
            in(f, "not a shared library (the ELF file is a relocatable object)"));
}

TEST(LoaderRefuses, ADirectory) {
  EXPECT_EQ(refusal_of(good_dir()),
            in(good_dir(), "not a shared library (it is a directory, not a regular file)"));
}

TEST(LoaderRefuses, AFifoWithoutOpeningIt) {
  // Opening a FIFO blocks until a writer comes: were it opened, this test
  // would hang (ctest's timeout), not fail.
  TempDir dir;
  const auto f = dir.path() / "fifo.so";
  ASSERT_EQ(::mkfifo(f.c_str(), 0600), 0) << std::strerror(errno);
  EXPECT_EQ(refusal_of(f), in(f, "not a shared library (it is a FIFO, not a regular file)"));
}

TEST(LoaderRefuses, AMissingFile) {
  const auto f = broken_dir() / "does_not_exist.so";
  EXPECT_EQ(refusal_of(f), in(f, "cannot read: No such file or directory"));
}

TEST(LoaderRefuses, ALibraryWithoutTheEntryPoint) {
  EXPECT_EQ(refusal_of(broken("broken_no_entry.so")),
            in(broken("broken_no_entry.so"),
               "no entry point 'vfix_get_entry' (nor ABI 1's 'vfix_plugin_entry')"));
}

TEST(LoaderRefuses, AnEntryReturningNull) {
  EXPECT_EQ(refusal_of(broken("broken_null_entry.so")),
            in(broken("broken_null_entry.so"), "vfix_get_entry returned NULL"));
}

TEST(LoaderRefuses, AnotherAbiVersion) {
  EXPECT_EQ(refusal_of(broken("broken_abi_version.so")),
            in(broken("broken_abi_version.so"),
               "built against ABI 3.0.0; this vfix speaks ABI 2.1 (and adapts ABI 1.x): rebuild "
               "the plugin against this vfix's <vfix/sdk.hpp> (an SDK plugin needs no source "
               "change)"));
}

TEST(LoaderRefuses, ADescriptorSmallerThanAbi2) {
  EXPECT_EQ(refusal_of(broken("broken_struct_size.so")),
            in(broken("broken_struct_size.so"),
               "descriptor struct_size 16 is smaller than ABI 2's " +
                   std::to_string(sizeof(vfix_plugin_descriptor))));
}

TEST(LoaderRefuses, ABehaviorWithoutItsInterface) {
  EXPECT_EQ(refusal_of(broken("broken_behavior_kind.so")),
            in(broken("broken_behavior_kind.so"),
               "get_interface(\"vfix.behavior/1\") returned NULL: a behavior must provide it"));
}

TEST(LoaderRefuses, ADefaultOutsideItsRange) {
  EXPECT_EQ(refusal_of(broken("broken_schema_range.so")),
            in(broken("broken_schema_range.so"),
               "parameter 'stiffness': default 9000 N/m is outside [0, 5000] N/m"));
}

TEST(LoaderRefuses, AnUnknownUnit) {
  EXPECT_EQ(refusal_of(broken("broken_schema_unit.so")),
            in(broken("broken_schema_unit.so"), "unit 'furlong' of parameter 'x' is unknown"));
}

TEST(LoaderRefuses, AnEmptyName) {
  EXPECT_EQ(refusal_of(broken("broken_schema_name.so")),
            in(broken("broken_schema_name.so"), "name is empty"));
}

TEST(LoaderRefuses, EverySchemaErrorOnOneLine) {
  EXPECT_EQ(refusal_of(broken("broken_schema_many.so")),
            in(broken("broken_schema_many.so"),
               "name 'Bad-Name' is not snake_case (lowercase words joined by '_', starting with "
               "a letter); "
               "version '1.0' is not a semantic version (MAJOR.MINOR.PATCH); "
               "unit 'N/mm' of parameter 'stiffness' is not coherent SI: declare 'N/m' and let "
               "the host convert; "
               "parameter 'stiffness' is declared twice (#0 and #1); "
               "parameter 'stiffness': min 5 is greater than max 0"));
}

TEST(LoaderRefuses, AMissingDependency) {
  EXPECT_EQ(refusal_of(broken("broken_missing_dep.so")),
            in(broken("broken_missing_dep.so"),
               "cannot load: libvfixtest_absent.so.3: cannot open shared object file: No such "
               "file or directory"));
}

TEST(LoaderRefuses, ADuplicateKindAndName) {
  Registry r;
  ASSERT_TRUE(r.load_file(good("testplugin_wall.so")));
  EXPECT_FALSE(r.load_file(broken("broken_dup_wall.so")));
  ASSERT_EQ(r.refusals().size(), 1u);
  EXPECT_EQ(r.refusals()[0].line(),
            in(broken("broken_dup_wall.so"), "duplicate fixture 'test_wall': already loaded from " +
                                                 good("testplugin_wall.so").string()));
  EXPECT_EQ(r.refusals()[0].file, broken("broken_dup_wall.so").string());
  // The first one stays.
  ASSERT_NE(r.find(VFIX_KIND_FIXTURE, "test_wall"), nullptr);
  EXPECT_EQ(r.find(VFIX_KIND_FIXTURE, "test_wall")->file, good("testplugin_wall.so"));
}

TEST(LoaderRefuses, TheSameFileTwice) {
  Registry r;
  ASSERT_TRUE(r.load_file(good("testplugin_device.so")));
  EXPECT_FALSE(r.load_file(good("testplugin_device.so")));
  ASSERT_EQ(r.refusals().size(), 1u);
  EXPECT_EQ(r.refusals()[0].reason, "duplicate device 'test_device': already loaded from " +
                                        good("testplugin_device.so").string());
}

TEST(LoaderRefuses, AnUnreadableDirectory) {
  Registry r;
  const auto dir = broken_dir() / "no_such_dir";
  r.scan_directory(dir);
  ASSERT_EQ(r.refusals().size(), 1u);
  EXPECT_EQ(r.refusals()[0].line(),
            in(dir, "cannot read the plugin directory: No such file or directory"));
}

TEST(Loader, BrokenPluginsNeverStopTheGoodOnes) {
  Registry r;
  r.scan_directory(good_dir());
  r.scan_directory(broken_dir());
  EXPECT_THAT(names(r), ElementsAre("test_wall", "test_device"));
  // Every file of broken/ refused, each with one line naming it.
  std::vector<std::string> files;
  for (const Refusal& f : r.refusals()) {
    files.push_back(std::filesystem::path(f.file).filename().string());
    EXPECT_EQ(f.line().find('\n'), std::string::npos) << f.line();
    EXPECT_EQ(std::filesystem::path(f.file).parent_path(), broken_dir());
  }
  EXPECT_THAT(files, ElementsAre("broken_abi_version.so", "broken_behavior_kind.so",
                                 "broken_dup_wall.so", "broken_missing_dep.so",
                                 "broken_no_entry.so", "broken_null_entry.so",
                                 "broken_schema_many.so", "broken_schema_name.so",
                                 "broken_schema_range.so", "broken_schema_unit.so",
                                 "broken_struct_size.so", "not_a_library.so"));
}

TEST(Loader, MixedDirectoryLoadsTheGoodOnesAndSkipsNonPlugins) {
  TempDir dir;
  for (const char* f : {"testplugin_wall.so", "testplugin_device.so"})
    std::filesystem::create_symlink(good(f), dir.path() / f);
  for (const char* f : {"broken_abi_version.so", "broken_no_entry.so", "not_a_library.so",
                        "broken_missing_dep.so"})
    std::filesystem::create_symlink(broken(f), dir.path() / f);
  std::ofstream(dir.path() / "README.txt") << "not a plugin\n";
  std::ofstream(dir.path() / "libhelper.so.3") << "not a plugin either\n";
  std::filesystem::create_directory(dir.path() / "sub.so");
  std::filesystem::create_directory(dir.path() / "nested");
  std::filesystem::create_symlink(good("testplugin_wall.so"), dir.path() / "nested" / "again.so");
  std::filesystem::create_symlink(dir.path() / "gone", dir.path() / "dangling.so");

  Registry r;
  r.scan_directory(dir.path());
  EXPECT_THAT(names(r), ElementsAre("test_wall", "test_device"));
  std::vector<std::string> refused;
  for (const Refusal& f : r.refusals()) refused.push_back(std::filesystem::path(f.file).filename());
  EXPECT_THAT(refused, ElementsAre("broken_abi_version.so", "broken_missing_dep.so",
                                   "broken_no_entry.so", "dangling.so", "not_a_library.so"));
  EXPECT_EQ(r.refusals()[3].line(),
            in(dir.path() / "dangling.so", "cannot read: No such file or directory"));
}

TEST(Loader, ARegistryCanMove) {
  Registry a;
  a.scan_directory(good_dir());
  const PluginEntry* wall = a.find(VFIX_KIND_FIXTURE, "test_wall");
  Registry b = std::move(a);
  EXPECT_EQ(b.find(VFIX_KIND_FIXTURE, "test_wall"), wall);
}

TEST(Loader, InstancesOutliveTheRegistry) {
  Host host;
  std::optional<FixtureInstance> wall;
  {
    Registry r;
    r.scan_directory(good_dir());
    const PluginEntry* e = r.find(VFIX_KIND_FIXTURE, "test_wall");
    ASSERT_NE(e, nullptr);
    std::string error;
    wall = FixtureInstance::create(*e, ParamSet(*e->desc), host, &error);
    ASSERT_TRUE(wall) << error;
  }
  // The registry and its reference are gone; the instance's keeps the code.
  vfix_fixture_input in{};
  in.struct_size = sizeof in;
  in.p_WT[2] = -0.01;
  vfix_vf_element out[2];
  EXPECT_EQ(wall->evaluate(in, out, 2), 1u);
  EXPECT_EQ(wall->info().max_stiffness, 500);
  wall.reset();
  std::vector<std::string> lines;
  host.drain([&](int32_t, std::string_view t) { lines.emplace_back(t); });
  EXPECT_THAT(lines, ElementsAre("test_wall 'wall': create", "test_wall 'wall': destroy"));
}

TEST(SearchPath, BundledThenEnvironmentThenExtra) {
  TempDir root;
  std::filesystem::create_directories(root.path() / "bin");
  std::filesystem::create_directories(root.path() / "plugins");
  const auto exe_dir = root.path() / "bin";
  EXPECT_THAT(plugin_search_path(exe_dir, "/a:/b", {"/c", "/d"}),
              ElementsAre(root.path() / "plugins", "/a", "/b", "/c", "/d"));
}

TEST(SearchPath, InstalledLayout) {
  TempDir root;
  std::filesystem::create_directories(root.path() / "bin");
  std::filesystem::create_directories(root.path() / "lib" / "vfix" / "plugins");
  EXPECT_THAT(plugin_search_path(root.path() / "bin", nullptr, {}),
              ElementsAre(root.path() / "lib" / "vfix" / "plugins"));
}

TEST(SearchPath, NoBundledDirectory) {
  TempDir root;
  EXPECT_THAT(plugin_search_path(root.path() / "bin", nullptr, {}), IsEmpty());
  EXPECT_THAT(plugin_search_path({}, "", {"/x"}), ElementsAre("/x"));
}

TEST(SearchPath, EmptyEntriesAndRepeatsAreDropped) {
  TempDir root;
  std::filesystem::create_directories(root.path() / "bin");
  std::filesystem::create_directories(root.path() / "plugins");
  const std::string again = (root.path() / "bin" / ".." / "plugins").string();
  const std::string env = ":/a::" + again + ":/a/:";
  EXPECT_THAT(plugin_search_path(root.path() / "bin", env.c_str(), {"/b", "/a"}),
              ElementsAre(root.path() / "plugins", "/a", "/b"));
}

TEST(SearchPath, ExecutableDir) {
  const std::filesystem::path dir = executable_dir();
  ASSERT_FALSE(dir.empty());
  EXPECT_TRUE(std::filesystem::exists(dir / "test_plugin_loader"));
}

}  // namespace
}  // namespace vfix::plugin
