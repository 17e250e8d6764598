// Opening the files a user names (meshes, curves, point sets, bags, scripts,
// plugins, and the files the commands write) without hanging on them.
//
// open() on a FIFO blocks until the other end opens it, a read of /dev/zero
// never ends, a UNIX socket cannot be opened at all, and a directory reads
// as an error deep inside a parser. Every reader of a user's path goes
// through here: the path is stat()ed before anything opens it, and refused
// with the kind of file it is when that is not a regular file. The open
// itself is O_NONBLOCK and checked again with fstat(), so that a path
// swapped for a FIFO between the stat and the open cannot block either; the
// descriptor is then set back to blocking for the reads.
//
// Threads: [any] (all of it allocates, and does blocking file I/O: never on
// the haptic thread). The messages follow the file's name: callers write
// "<file>: <message>".
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace vfix {

// Why a file was not opened or read.
struct FileError {
  // errno of the call that failed; 0 when the file is of the wrong kind or
  // too large (nothing failed, it was refused).
  int code = 0;
  // A phrase that follows the file's name: "is a FIFO, not a regular file",
  // "cannot open: No such file or directory", "cannot read: Input/output
  // error", "is larger than 16 MiB (the limit for this file)".
  std::string message;
};

// [any] The kind of file an st_mode says, with its article: "a FIFO", "a
// UNIX socket", "a character device", "a block device", "a directory", "a
// symbolic link", "a regular file", "a file of unknown type".
const char* file_kind_name(mode_t mode);

// [any] nullopt when `path` names a regular file (after symbolic links);
// otherwise why not: "is a FIFO, not a regular file", or "cannot open: ..."
// with the errno of the stat (a missing file, a forbidden directory).
// Nothing is opened.
std::optional<FileError> check_regular_file(const std::filesystem::path& path);

// An open file descriptor, closed when it goes out of scope.
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor();
  FileDescriptor(FileDescriptor&& o) noexcept : fd_(o.release()) {}
  FileDescriptor& operator=(FileDescriptor&& o) noexcept;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;

  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }
  // The descriptor, no longer closed by this object (for fdopen).
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

// [any] Opens a regular file for reading (O_RDONLY, O_CLOEXEC), blocking
// reads. Invalid, with *error set, when the path is not a regular file
// (checked before the open, and again on what was opened) or cannot be
// opened.
FileDescriptor open_regular_file(const std::filesystem::path& path, FileError* error);

// [any] Every byte of a regular file, read to its end (not to the size the
// stat gave: a file that changes while it is read is read as it is then).
// Refused past `max_bytes` ("is larger than ..."), with nothing read beyond
// max_bytes + 1.
std::optional<std::string> read_regular_file(const std::filesystem::path& path, FileError* error,
                                             std::size_t max_bytes = SIZE_MAX);

// [any] nullopt when `path` may be written by open_output_file: it does not
// exist yet, or is a regular file; otherwise why not ("is a FIFO, not a
// regular file"). Nothing is opened or created: for a command to say so
// before its work rather than after.
std::optional<FileError> check_output_file(const std::filesystem::path& path);

// [any] Opens (creating or truncating) a file to write: a new path, or an
// existing regular file. An existing FIFO, socket, device or directory is
// refused before it is opened, as above ("is a FIFO, not a regular file"),
// and what was opened is checked again with fstat(); the descriptor is
// blocking, O_CLOEXEC, created 0644 (less the umask).
FileDescriptor open_output_file(const std::filesystem::path& path, FileError* error);

// [any] Writes all of `bytes` to `fd` (retrying short writes and EINTR);
// false with *error ("cannot write: ...") otherwise.
bool write_all(int fd, const void* bytes, std::size_t size, FileError* error);

}  // namespace vfix
