#include "cli/source_watch.hpp"

namespace vfix::cli {

void SourceWatch::reset(std::vector<std::filesystem::path> files,
                        std::optional<std::filesystem::file_time_type> read_at) {
  files_ = std::move(files);
  seen_ = stamps();
  settling_.reset();
  if (!read_at) return;
  for (Stamp& s : seen_)
    if (s.exists && s.mtime >= *read_at) s = Stamp{};  // not seen: the next polls report it
}

std::vector<SourceWatch::Stamp> SourceWatch::stamps() const {
  std::vector<Stamp> out(files_.size());
  for (std::size_t i = 0; i < files_.size(); ++i) {
    // A file an editor is replacing may be missing for a moment: a stamp of
    // its own, never an error.
    std::error_code ec;
    const auto mtime = std::filesystem::last_write_time(files_[i], ec);
    if (ec) continue;
    const auto size = std::filesystem::file_size(files_[i], ec);
    if (ec) continue;
    out[i] = Stamp{true, mtime, size};
  }
  return out;
}

bool SourceWatch::poll() {
  std::vector<Stamp> now = stamps();
  if (now == seen_) {
    settling_.reset();
    return false;
  }
  if (settling_ && *settling_ == now) {
    seen_ = std::move(now);
    settling_.reset();
    return true;
  }
  settling_ = std::move(now);
  return false;
}

}  // namespace vfix::cli
