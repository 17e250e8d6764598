// `vfix run --watch`: whether a script's files (SceneSpec::sources) changed
// on disk, by their modification time and size, polled by the main thread.
//
// A change is reported once it has held still for one poll: an editor that
// truncates and then writes a file (or a slow copy) would otherwise be
// compiled half-written, refused, and compiled again.
//
// [main]
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace vfix::cli {

class SourceWatch {
 public:
  SourceWatch() = default;
  // Watch `files`, taking their present state as seen; but a file written
  // at or after `read_at` (when the compile that listed them began) counts
  // as changed, so that an edit made while the script was being compiled
  // and built is not lost.
  explicit SourceWatch(std::vector<std::filesystem::path> files) { reset(std::move(files)); }
  void reset(std::vector<std::filesystem::path> files,
             std::optional<std::filesystem::file_time_type> read_at = std::nullopt);

  // One poll: true when the files differ from what was last seen and did not
  // change since the previous poll; what they are now is then "seen".
  bool poll();

  const std::vector<std::filesystem::path>& files() const noexcept { return files_; }

 private:
  struct Stamp {
    bool exists = false;
    std::filesystem::file_time_type mtime{};
    std::uintmax_t size = 0;
    bool operator==(const Stamp&) const = default;
  };
  std::vector<Stamp> stamps() const;

  std::vector<std::filesystem::path> files_;
  std::vector<Stamp> seen_;
  std::optional<std::vector<Stamp>> settling_;  // a change seen once, not yet still
};

}  // namespace vfix::cli
