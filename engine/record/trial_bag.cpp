#include "record/trial_bag.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "record/bag_scan.hpp"
#include "record/ros_messages.hpp"
#include "record/trial_recorder.hpp"

namespace vfix::record {

const std::vector<TrialBag::V3>* TrialBag::fixture(std::string_view label) const noexcept {
  for (std::size_t k = 0; k < fixture_labels.size() && k < fixture_f.size(); ++k)
    if (fixture_labels[k] == label) return &fixture_f[k];
  return nullptr;
}

std::string_view TrialBag::mode_at(double time) const noexcept {
  std::string_view m;
  for (const auto& [tm, name] : modes) {
    if (tm > time) break;
    m = name;
  }
  return m;
}

namespace {

// What a connection carries.
enum class Role : uint8_t {
  master_pose, master_force, slave_pose, slave_force, setpoint, perceived,  // stamped, per tick
  mode, event, script,                                                      // strings
  fixture,
  other,
};
constexpr unsigned kStampedRoles = 6;

struct Conn {
  Role role = Role::other;
  uint32_t fixture = 0;  // Role::fixture: its index in fixture_labels
};

const MessageType& type_of(Role r) {
  switch (r) {
    case Role::master_pose:
    case Role::slave_pose:
    case Role::setpoint: return pose_stamped_type();
    case Role::master_force:
    case Role::slave_force:
    case Role::fixture: return wrench_stamped_type();
    case Role::perceived: return point_stamped_type();
    case Role::mode:
    case Role::event:
    case Role::script:
    case Role::other: break;
  }
  return string_type();
}

std::size_t values_of(Role r) {
  const MessageType& t = type_of(r);
  if (&t == &pose_stamped_type()) return 7;
  if (&t == &wrench_stamped_type()) return 6;
  return 3;
}

const char* role_name(Role r) {
  switch (r) {
    case Role::master_pose: return "master pose";
    case Role::master_force: return "master force";
    case Role::slave_pose: return "slave pose";
    case Role::slave_force: return "slave force";
    case Role::setpoint: return "slave setpoint";
    case Role::perceived: return "perceived point";
    case Role::mode: return "mode";
    case Role::event: return "event";
    case Role::script: return "script";
    case Role::fixture: return "fixture wrench";
    case Role::other: break;
  }
  return "other";
}

std::optional<Conn> classify(std::string_view topic, std::vector<std::string>& labels) {
  static const std::pair<std::string_view, Role> kFixed[] = {
      {kTrialMasterPose, Role::master_pose}, {kTrialMasterForce, Role::master_force},
      {kTrialSlavePose, Role::slave_pose},   {kTrialSlaveForce, Role::slave_force},
      {kTrialSlaveSetpoint, Role::setpoint}, {kTrialPerceived, Role::perceived},
      {kTrialMode, Role::mode},              {kTrialEvent, Role::event},
  };
  for (const auto& [name, role] : kFixed)
    if (topic == name) return Conn{role, 0};
  if (topic == kSessionScript) return Conn{Role::script, 0};
  constexpr std::string_view kPre = "/vfix/fixture/", kPost = "/wrench";
  if (topic.size() > kPre.size() + kPost.size() && topic.starts_with(kPre) &&
      topic.ends_with(kPost)) {
    const std::string label(topic.substr(kPre.size(), topic.size() - kPre.size() - kPost.size()));
    for (uint32_t k = 0; k < labels.size(); ++k)
      if (labels[k] == label) return Conn{Role::fixture, k};
    labels.push_back(label);
    return Conn{Role::fixture, static_cast<uint32_t>(labels.size() - 1)};
  }
  return std::nullopt;
}

class TrialSink final : public BagSink {
 public:
  bool connection(uint32_t id, std::string_view topic, std::string_view type,
                  std::string_view md5, std::string* why) override {
    const std::optional<Conn> c = classify(topic, labels_);
    if (c) {
      const MessageType& want = type_of(c->role);
      if (type != want.name || md5 != want.md5sum) {
        *why = "connection " + std::to_string(id) + " (" + std::string(topic) +
               "): expected type " + std::string(want.name) + " md5sum " +
               std::string(want.md5sum) + ", got " + std::string(type) + " " + std::string(md5);
        return false;
      }
    }
    connections_[id] = c ? *c : Conn{};
    return true;
  }

  bool message(uint32_t id, uint64_t time_ns, std::span<const uint8_t> data, uint64_t data_at,
               uint64_t record_at, std::string* why, uint64_t* where) override {
    const auto it = connections_.find(id);
    if (it == connections_.end() || it->second.role == Role::other) {
      ++other_messages;
      return true;
    }
    const Conn c = it->second;
    Message m;
    m.conn = c;
    m.at = record_at;
    std::size_t at = 0;
    if (c.role == Role::mode || c.role == Role::event || c.role == Role::script) {
      auto text = decode_string(data, why, &at);
      if (!text) {
        *where = data_at + at;
        return false;
      }
      m.text = std::move(*text);
      m.t = static_cast<double>(time_ns / 1000000000u) + static_cast<double>(time_ns % 1000000000u) * 1e-9;
    } else {
      const auto d = decode_stamped(type_of(c.role).name, values_of(c.role), data, why, &at);
      if (!d) {
        *where = data_at + at;
        return false;
      }
      m.stamped = *d;
    }
    pending_.push_back(std::move(m));
    return true;
  }

  void discard() override { pending_.clear(); }

  bool commit(std::string* why, uint64_t* where) override {
    for (Message& msg : pending_) {
      *where = msg.at;
      if (msg.conn.role == Role::script) {
        script = std::move(msg.text);
        continue;
      }
      if (msg.conn.role == Role::mode || msg.conn.role == Role::event) {
        (msg.conn.role == Role::mode ? modes : events).emplace_back(msg.t, std::move(msg.text));
        continue;
      }
      const uint32_t seq = msg.stamped.header.seq;
      const double t = msg.stamped.header.stamp.seconds();
      auto [it, inserted] = by_seq_.emplace(seq, ticks_.size());
      if (inserted) {
        Tick k;
        k.seq = seq;
        k.at = msg.at;
        k.t = t;
        ticks_.push_back(std::move(k));
      }
      Tick& k = ticks_[it->second];
      const std::string who = std::string(role_name(msg.conn.role)) + " message for tick seq " +
                              std::to_string(seq);
      if (k.t != t) {
        *why = who + " has another stamp than the tick's first message";
        return false;
      }
      const auto& v = msg.stamped.values;
      if (msg.conn.role == Role::fixture) {
        const uint32_t f = msg.conn.fixture;
        if (k.fixtures.size() <= f) {
          k.fixtures.resize(f + 1);
          k.have_fixture.resize(f + 1, 0);
        }
        if (k.have_fixture[f]) {
          *why = "a second " + who + " (" + labels_[f] + ")";
          return false;
        }
        k.have_fixture[f] = 1;
        k.fixtures[f] = {v[0], v[1], v[2]};
        continue;
      }
      const auto bit = static_cast<uint8_t>(1u << static_cast<unsigned>(msg.conn.role));
      if (k.have & bit) {
        *why = "a second " + who;
        return false;
      }
      k.have |= bit;
      k.values[static_cast<unsigned>(msg.conn.role)] = v;
    }
    pending_.clear();
    return true;
  }

  bool finish(TrialBag& bag, std::string* why, uint64_t* where) {
    auto bit = [](Role r) { return static_cast<uint8_t>(1u << static_cast<unsigned>(r)); };
    const uint8_t slave = bit(Role::slave_pose) | bit(Role::slave_force) | bit(Role::setpoint);
    bool any_slave = false, any_perceived = false;
    for (const Tick& k : ticks_) {
      any_slave |= (k.have & slave) != 0;
      any_perceived |= (k.have & bit(Role::perceived)) != 0;
    }
    bag.fixture_labels = labels_;
    bag.fixture_f.assign(labels_.size(), {});
    const std::size_t n = ticks_.size();
    bag.t.reserve(n);
    bag.master_p.reserve(n);
    bag.master_q.reserve(n);
    bag.master_f.reserve(n);
    for (auto& f : bag.fixture_f) f.reserve(n);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const Tick& k : ticks_) {
      *where = k.at;
      const std::string who = "tick seq " + std::to_string(k.seq);
      if (!(k.have & bit(Role::master_pose))) {
        *why = who + ": expected a " + std::string(kTrialMasterPose) + " message, found none";
        return false;
      }
      if (!(k.have & bit(Role::master_force))) {
        *why = who + ": expected a " + std::string(kTrialMasterForce) + " message, found none";
        return false;
      }
      if (any_slave && (k.have & slave) != slave) {
        *why = who + ": expected the slave's pose, force and setpoint messages (as other ticks "
                     "have), found " +
               std::to_string(((k.have & bit(Role::slave_pose)) != 0) +
                              ((k.have & bit(Role::slave_force)) != 0) +
                              ((k.have & bit(Role::setpoint)) != 0)) +
               " of them";
        return false;
      }
      for (std::size_t f = 0; f < labels_.size(); ++f) {
        if (f >= k.have_fixture.size() || !k.have_fixture[f]) {
          *why = who + ": expected a " + trial_fixture_topic(labels_[f]) +
                 " message (every tick carries every fixture), found none";
          return false;
        }
        bag.fixture_f[f].push_back(k.fixtures[f]);
      }
      auto v3 = [&](Role r) {
        const auto& v = k.values[static_cast<unsigned>(r)];
        return TrialBag::V3{v[0], v[1], v[2]};
      };
      auto q = [&](Role r) {
        const auto& v = k.values[static_cast<unsigned>(r)];
        return TrialBag::Q{v[3], v[4], v[5], v[6]};
      };
      bag.t.push_back(k.t);
      bag.master_p.push_back(v3(Role::master_pose));
      bag.master_q.push_back(q(Role::master_pose));
      bag.master_f.push_back(v3(Role::master_force));
      if (any_slave) {
        bag.slave_p.push_back(v3(Role::slave_pose));
        bag.slave_q.push_back(q(Role::slave_pose));
        bag.slave_f.push_back(v3(Role::slave_force));
        bag.slave_setpoint.push_back(v3(Role::setpoint));
      }
      if (any_perceived)
        bag.perceived.push_back((k.have & bit(Role::perceived)) ? v3(Role::perceived)
                                                                : TrialBag::V3{nan, nan, nan});
    }
    bag.modes = std::move(modes);
    bag.events = std::move(events);
    bag.script = std::move(script);
    return true;
  }

  uint64_t other_messages = 0;
  std::vector<std::pair<double, std::string>> modes, events;
  std::string script;

 private:
  struct Message {
    Conn conn;
    DecodedStamped stamped;
    std::string text;
    double t = 0;
    uint64_t at = 0;
  };
  struct Tick {
    uint32_t seq = 0;
    uint64_t at = 0;
    double t = 0;
    uint8_t have = 0;  // bit per stamped Role
    std::array<std::array<double, 7>, kStampedRoles> values{};
    std::vector<TrialBag::V3> fixtures;
    std::vector<uint8_t> have_fixture;
  };
  std::map<uint32_t, Conn> connections_;
  std::vector<std::string> labels_;
  std::vector<Message> pending_;
  std::vector<Tick> ticks_;
  std::unordered_map<uint32_t, std::size_t> by_seq_;
};

}  // namespace

std::optional<TrialBag> parse_trial_bag(std::span<const uint8_t> bytes, std::string_view name,
                                        BagReadError* error) {
  TrialSink sink;
  BagScan scan;
  if (!scan_bag(bytes, name, sink, &scan, error)) return std::nullopt;
  TrialBag bag;
  std::string why;
  uint64_t where = 0;
  if (!sink.finish(bag, &why, &where)) {
    *error = {std::string(name), where, std::move(why), true};
    return std::nullopt;
  }
  take_scan(bag, std::move(scan), sink.other_messages);
  return bag;
}

std::optional<TrialBag> read_trial_bag(const std::filesystem::path& path, BagReadError* error) {
  const std::string name = path.string();
  const std::optional<std::string> bytes = read_bag_file(path, error);
  if (!bytes) return std::nullopt;
  std::optional<TrialBag> bag = parse_trial_bag(
      std::span(reinterpret_cast<const uint8_t*>(bytes->data()), bytes->size()), name, error);
  if (bag && bag->truncated_tail && bag->t.empty()) {
    *error = {name, bag->used_bytes,
              "no readable tick (expected at least one whole flush: a chunk and its index "
              "data): " + bag->truncation,
              true};
    return std::nullopt;
  }
  return bag;
}

}  // namespace vfix::record
