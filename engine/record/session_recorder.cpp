#include "record/session_recorder.hpp"

#include <utility>
#include <vector>

namespace vfix::record {

bool SessionBagWriter::open(const std::filesystem::path& path, TrialLayout layout,
                            std::string* error) {
  if (std::string why = topics_.reset(std::move(layout)); !why.empty()) {
    *error = path.string() + ": " + why;
    return false;
  }
  std::vector<BagConnection> table = exploration_connections();
  for (BagConnection& c : topics_.connections()) table.push_back(std::move(c));
  return bag_.open(path, std::move(table), error);
}

bool SessionBagWriter::add(const ExplorationSample& sample, std::string* error) {
  if (!bag_.add(sample, error)) return false;
  ++exploration_;
  return true;
}

bool SessionBagWriter::add(const TrialSample& sample, std::string* error) {
  if (!topics_.add(bag_, kSessionTrialBase, sample, error)) return false;
  ++ticks_;
  return true;
}

bool SessionBagWriter::flush(std::string* error) {
  if (!bag_.flush(error)) return false;
  flushed_exploration_ = exploration_;
  flushed_ticks_ = ticks_;
  return true;
}

bool SessionBagWriter::close(std::string* error, bool sync) {
  if (!bag_.close(error, sync)) return false;
  flushed_exploration_ = exploration_;
  flushed_ticks_ = ticks_;
  return true;
}

std::unique_ptr<SessionRecorder> SessionRecorder::start(const std::filesystem::path& path,
                                                        TrialLayout layout,
                                                        const RecorderOptions& options,
                                                        std::string* error) {
  auto impl = Impl::start(path, options, error, std::move(layout));
  if (!impl) return nullptr;
  return std::unique_ptr<SessionRecorder>(new SessionRecorder(std::move(impl)));
}

}  // namespace vfix::record
