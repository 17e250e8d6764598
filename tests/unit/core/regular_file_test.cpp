// core/regular_file: what is refused before it is opened (and so cannot
// block), what is read, and what the descriptor is left as. A FIFO that
// were opened would block the test (ctest's timeout), not fail it: the
// FIFO cases fail on a helper that opens first.
#include "core/regular_file.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace vfix {
namespace {

namespace fs = std::filesystem;

class RegularFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "vfix-core-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << std::strerror(errno);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path file(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path fifo(const std::string& name) {
    const fs::path p = dir_ / name;
    EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0) << std::strerror(errno);
    return p;
  }
  fs::path dir_;
};

TEST_F(RegularFile, ReadsARegularFileAndALinkToOne) {
  const fs::path p = file("a.txt", std::string("one\0two", 7));
  fs::create_symlink(p, dir_ / "link.txt");
  FileError e;
  const auto text = read_regular_file(p, &e);
  ASSERT_TRUE(text) << e.message;
  EXPECT_EQ(*text, std::string("one\0two", 7));
  const auto via_link = read_regular_file(dir_ / "link.txt", &e);
  ASSERT_TRUE(via_link) << e.message;
  EXPECT_EQ(*via_link, *text);
}

TEST_F(RegularFile, RefusesEachOtherKindByName) {
  FileError e;
  EXPECT_FALSE(read_regular_file(fifo("f"), &e));
  EXPECT_EQ(e.code, 0);
  EXPECT_EQ(e.message, "is a FIFO, not a regular file");
  EXPECT_FALSE(read_regular_file("/dev/zero", &e));
  EXPECT_EQ(e.message, "is a character device, not a regular file");
  EXPECT_FALSE(read_regular_file(dir_, &e));
  EXPECT_EQ(e.message, "is a directory, not a regular file");
  fs::create_symlink("/dev/null", dir_ / "null.stl");
  EXPECT_FALSE(open_regular_file(dir_ / "null.stl", &e));
  EXPECT_EQ(e.message, "is a character device, not a regular file");
  EXPECT_EQ(check_regular_file(dir_ / "null.stl")->message, e.message);
}

TEST_F(RegularFile, AMissingFileCarriesItsErrno) {
  FileError e;
  EXPECT_FALSE(read_regular_file(dir_ / "none", &e));
  EXPECT_EQ(e.code, ENOENT);
  EXPECT_EQ(e.message, "cannot open: No such file or directory");
  const std::string with_nul("a\0b", 3);
  EXPECT_FALSE(read_regular_file(fs::path(with_nul), &e));
  EXPECT_EQ(e.message, "has a NUL character in its name");
}

TEST_F(RegularFile, RefusesPastTheLimitWithoutReadingOn) {
  const fs::path p = file("big", std::string(100, 'x'));
  FileError e;
  EXPECT_TRUE(read_regular_file(p, &e, 100));
  EXPECT_FALSE(read_regular_file(p, &e, 99));
  EXPECT_EQ(e.code, 0);
  EXPECT_EQ(e.message, "is larger than 99 bytes (the limit for this file)");
}

TEST_F(RegularFile, TheDescriptorIsBlockingAndCloseOnExec) {
  FileError e;
  const FileDescriptor fd = open_regular_file(file("a", "x"), &e);
  ASSERT_TRUE(fd) << e.message;
  EXPECT_EQ(::fcntl(fd.get(), F_GETFL) & O_NONBLOCK, 0);
  EXPECT_NE(::fcntl(fd.get(), F_GETFD) & FD_CLOEXEC, 0);
  const FileDescriptor out = open_output_file(dir_ / "new", &e);
  ASSERT_TRUE(out) << e.message;
  EXPECT_EQ(::fcntl(out.get(), F_GETFL) & O_NONBLOCK, 0);
  EXPECT_NE(::fcntl(out.get(), F_GETFD) & FD_CLOEXEC, 0);
}

TEST_F(RegularFile, OutputsAreNewOrRegularFiles) {
  FileError e;
  {
    const FileDescriptor out = open_output_file(dir_ / "new.csv", &e);
    ASSERT_TRUE(out) << e.message;
    ASSERT_TRUE(write_all(out.get(), "abc", 3, &e)) << e.message;
  }
  {
    // An existing regular file is truncated.
    const FileDescriptor out = open_output_file(dir_ / "new.csv", &e);
    ASSERT_TRUE(out) << e.message;
    ASSERT_TRUE(write_all(out.get(), "d", 1, &e)) << e.message;
  }
  EXPECT_EQ(*read_regular_file(dir_ / "new.csv", &e), "d");
  // A FIFO with a reader would accept the open; it is refused all the same.
  const fs::path f = fifo("out.fifo");
  const int reader = ::open(f.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0) << std::strerror(errno);
  EXPECT_FALSE(open_output_file(f, &e));
  EXPECT_EQ(e.message, "is a FIFO, not a regular file");
  ::close(reader);
  EXPECT_FALSE(open_output_file(f, &e));
  EXPECT_EQ(e.message, "is a FIFO, not a regular file");
  EXPECT_FALSE(open_output_file("/dev/null", &e));
  EXPECT_EQ(e.message, "is a character device, not a regular file");
  EXPECT_FALSE(open_output_file(dir_, &e));
  EXPECT_EQ(e.message, "is a directory, not a regular file");
  EXPECT_FALSE(check_output_file(dir_ / "not-yet"));
  EXPECT_FALSE(check_output_file(dir_ / "new.csv"));
  EXPECT_EQ(check_output_file(f)->message, "is a FIFO, not a regular file");
  EXPECT_FALSE(open_output_file(dir_ / "no-such-dir" / "x", &e));
  EXPECT_EQ(e.code, ENOENT);
  EXPECT_EQ(e.message, "cannot create: No such file or directory");
}

}  // namespace
}  // namespace vfix
