#include "record/trial_recorder.hpp"

#include <cmath>
#include <set>

#include "record/ros_messages.hpp"

namespace vfix::record {

namespace {

bool ros_name_ok(std::string_view s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!alpha(s[0])) return false;
  for (char c : s)
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  return true;
}

std::string default_event_text(uint16_t code, uint16_t arg) {
  return "event " + std::to_string(code) + " " + std::to_string(arg);
}

}  // namespace

std::string trial_fixture_topic(std::string_view label) {
  return "/vfix/fixture/" + std::string(label) + "/wrench";
}

std::string check_trial_layout(const TrialLayout& layout) {
  if (layout.fixtures.size() > kMaxTrialFixtures)
    return "trial bag: " + std::to_string(layout.fixtures.size()) + " fixtures (at most " +
           std::to_string(kMaxTrialFixtures) + " have topics)";
  std::set<std::string> seen;
  for (const std::string& f : layout.fixtures) {
    if (!ros_name_ok(f))
      return "trial bag: fixture label '" + f +
             "' cannot name a topic (expected a letter or '_', then letters, digits or '_')";
    if (!seen.insert(f).second) return "trial bag: fixture label '" + f + "' appears twice";
  }
  return {};
}

std::string TrialTopics::reset(TrialLayout layout) {
  if (std::string why = check_trial_layout(layout); !why.empty()) return why;
  layout_ = std::move(layout);
  if (layout_.event_text == nullptr) layout_.event_text = &default_event_text;
  message_.reserve(256);
  last_mode_ = kNoTrialMode;
  mode_published_ = false;
  script_published_ = false;
  return {};
}

std::vector<BagConnection> TrialTopics::connections() const {
  std::vector<BagConnection> table = {
      {std::string(kTrialMasterPose), pose_stamped_type()},
      {std::string(kTrialMasterForce), wrench_stamped_type()},
      {std::string(kTrialSlavePose), pose_stamped_type()},
      {std::string(kTrialSlaveForce), wrench_stamped_type()},
      {std::string(kTrialSlaveSetpoint), pose_stamped_type()},
      {std::string(kTrialMode), string_type()},
      {std::string(kTrialEvent), string_type()},
      {std::string(kTrialPerceived), point_stamped_type()},
  };
  for (const std::string& f : layout_.fixtures)
    table.push_back({trial_fixture_topic(f), wrench_stamped_type()});
  if (!layout_.script.empty()) table.push_back({std::string(kSessionScript), string_type()});
  return table;
}

bool TrialBagWriter::open(const std::filesystem::path& path, TrialLayout layout,
                          std::string* error) {
  if (std::string why = topics_.reset(std::move(layout)); !why.empty()) {
    *error = path.string() + ": " + why;
    return false;
  }
  return bag_.open(path, topics_.connections(), error);
}

bool TrialTopics::add(BagWriter& bag, uint32_t base, const TrialSample& s, std::string* error) {
  const auto h = bag.begin_sample(s.t, error);
  if (!h) return false;
  const RosTime t = h->stamp;
  auto put = [&](uint32_t conn) { bag.add_message(base + conn, t, message_); };
  message_.clear();
  encode_pose_stamped(message_, *h, s.master_p.data(), s.master_q.data());
  put(0);
  message_.clear();
  encode_wrench_stamped(message_, *h, s.master_f.data());
  put(1);
  if (s.has_slave) {
    message_.clear();
    encode_pose_stamped(message_, *h, s.slave_p.data(), s.slave_q.data());
    put(2);
    message_.clear();
    encode_wrench_stamped(message_, *h, s.slave_f.data());
    put(3);
    message_.clear();
    encode_pose_stamped(message_, *h, s.setpoint_p.data(), s.setpoint_q.data());
    put(4);
  }
  if (s.mode < layout_.modes.size() && (!mode_published_ || s.mode != last_mode_)) {
    message_.clear();
    encode_string(message_, layout_.modes[s.mode]);
    put(5);
    mode_published_ = true;
    last_mode_ = s.mode;
  }
  if (s.event_code != 0) {
    message_.clear();
    encode_string(message_, layout_.event_text(s.event_code, s.event_arg));
    put(6);
  }
  if (std::isfinite(s.perceived[0]) && std::isfinite(s.perceived[1]) &&
      std::isfinite(s.perceived[2])) {
    message_.clear();
    encode_vector_stamped(message_, *h, s.perceived.data());  // PointStamped: the same bytes
    put(7);
  }
  // Every fixture of the layout on every tick (zero when it rendered
  // nothing): the series stay aligned with the ticks.
  for (uint32_t k = 0; k < layout_.fixtures.size(); ++k) {
    message_.clear();
    const std::array<double, 3> zero{};
    encode_wrench_stamped(message_, *h, k < s.fixture_count ? s.fixture_f[k].data() : zero.data());
    put(kTrialFixedTopics + k);
  }
  if (!script_published_ && !layout_.script.empty()) {
    message_.clear();
    encode_string(message_, layout_.script);
    put(kTrialFixedTopics + static_cast<uint32_t>(layout_.fixtures.size()));
    script_published_ = true;
  }
  return true;
}

std::unique_ptr<TrialRecorder> TrialRecorder::start(const std::filesystem::path& path,
                                                    TrialLayout layout,
                                                    const RecorderOptions& options,
                                                    std::string* error) {
  auto impl = Impl::start(path, options, error, std::move(layout));
  if (!impl) return nullptr;
  return std::unique_ptr<TrialRecorder>(new TrialRecorder(std::move(impl)));
}

}  // namespace vfix::record
