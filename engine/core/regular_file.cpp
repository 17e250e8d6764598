#include "core/regular_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace vfix {

namespace {

FileError errno_error(const char* what, int code) {
  return {code, std::string(what) + ": " + std::strerror(code)};
}

FileError kind_error(mode_t mode) {
  return {0, std::string("is ") + file_kind_name(mode) + ", not a regular file"};
}

void set(FileError* error, FileError e) {
  if (error != nullptr) *error = std::move(e);
}

// A path with a NUL in it names another file to the kernel (the prefix).
bool has_nul(const std::filesystem::path& path) {
  return path.native().find('\0') != std::string::npos;
}

const FileError kNulError{0, "has a NUL character in its name"};

std::string size_text(std::size_t bytes) {
  constexpr std::size_t kMiB = std::size_t{1} << 20;
  if (bytes >= kMiB && bytes % kMiB == 0) return std::to_string(bytes / kMiB) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// Back to blocking reads and writes: O_NONBLOCK was only for the open (a
// regular file ignores it, but whoever gets the descriptor should not
// have to know that).
bool clear_nonblock(int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  return flags >= 0 && ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) == 0;
}

// What was opened must still be a regular file: the path may have been
// replaced since the stat.
FileDescriptor checked(FileDescriptor fd, FileError* error) {
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    set(error, errno_error("cannot examine", errno));
    return {};
  }
  if (!S_ISREG(st.st_mode)) {
    set(error, kind_error(st.st_mode));
    return {};
  }
  if (!clear_nonblock(fd.get())) {
    set(error, errno_error("cannot open", errno));
    return {};
  }
  return fd;
}

}  // namespace

const char* file_kind_name(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a UNIX socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "a file of unknown type";
}

std::optional<FileError> check_regular_file(const std::filesystem::path& path) {
  if (has_nul(path)) return kNulError;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno_error("cannot open", errno);
  if (!S_ISREG(st.st_mode)) return kind_error(st.st_mode);
  return std::nullopt;
}

FileDescriptor::~FileDescriptor() {
  if (fd_ >= 0) ::close(fd_);
}

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.release();
  }
  return *this;
}

FileDescriptor open_regular_file(const std::filesystem::path& path, FileError* error) {
  if (std::optional<FileError> bad = check_regular_file(path)) {
    set(error, std::move(*bad));
    return {};
  }
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
  if (!fd) {
    set(error, errno_error("cannot open", errno));
    return {};
  }
  return checked(std::move(fd), error);
}

std::optional<std::string> read_regular_file(const std::filesystem::path& path, FileError* error,
                                             std::size_t max_bytes) {
  FileDescriptor fd = open_regular_file(path, error);
  if (!fd) return std::nullopt;
  const std::size_t cap = max_bytes == SIZE_MAX ? max_bytes : max_bytes + 1;
  std::string out;
  struct stat st {};
  if (::fstat(fd.get(), &st) == 0 && st.st_size > 0)
    out.reserve(std::min<std::size_t>(static_cast<std::size_t>(st.st_size), cap));
  char buf[65536];
  while (out.size() < cap) {
    const std::size_t want = std::min(sizeof buf, cap - out.size());
    const ssize_t n = ::read(fd.get(), buf, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      set(error, errno_error("cannot read", errno));
      return std::nullopt;
    }
    if (n == 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  if (out.size() > max_bytes) {
    set(error, {0, "is larger than " + size_text(max_bytes) + " (the limit for this file)"});
    return std::nullopt;
  }
  return out;
}

std::optional<FileError> check_output_file(const std::filesystem::path& path) {
  if (has_nul(path)) return kNulError;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return kind_error(st.st_mode);
  return std::nullopt;
}

FileDescriptor open_output_file(const std::filesystem::path& path, FileError* error) {
  if (std::optional<FileError> bad = check_output_file(path)) {
    set(error, std::move(*bad));
    return {};
  }
  struct stat st {};
  // O_NONBLOCK: a FIFO put in the path's place since the stat fails the
  // open (ENXIO, no reader) or is refused by the fstat, never blocks it.
  FileDescriptor fd(
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NONBLOCK | O_NOCTTY | O_CLOEXEC, 0644));
  if (!fd) {
    const int code = errno;
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      set(error, kind_error(st.st_mode));
    else
      set(error, errno_error("cannot create", code));
    return {};
  }
  return checked(std::move(fd), error);
}

bool write_all(int fd, const void* bytes, std::size_t size, FileError* error) {
  const auto* p = static_cast<const char*>(bytes);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      set(error, errno_error("cannot write", errno));
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace vfix
