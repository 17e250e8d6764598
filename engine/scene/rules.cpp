#include "scene/rules.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include "model/model_library.hpp"
#include "scene/mode_set.hpp"

namespace vfix {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

std::string where(const RuleSpec& r) {
  const std::string at = r.origin.text();
  return at.empty() ? std::string("rule") : at + ": rule";
}

bool compare(double value, Compare c, double threshold) noexcept {
  // A missing quantity (NaN: no slave, no mode, a failed query) is never
  // true, so a rule on it cannot fire by accident.
  switch (c) {
    case Compare::kLess: return value < threshold;
    case Compare::kLessEqual: return value <= threshold;
    case Compare::kGreater: return value > threshold;
    case Compare::kGreaterEqual: return value >= threshold;
  }
  return false;
}

}  // namespace

struct RuleRunner::Rule {
  const RuleSpec* spec = nullptr;      // in rules_, which never changes size
  std::vector<uint32_t> in_modes;      // ModeSet indices
  uint32_t done_mode = ModeSet::kNone; // DoneEvent
  bool slave_device = false;           // the trigger's device is the slave
  const model::Model* model = nullptr; // Condition kDistance
  vfix_query_cache cache{};            // this thread's coherent query state
  std::vector<uint32_t> switch_to;     // per action: the mode index, or kNone
  bool was_true = false;               // the trigger's last value while armed
  bool timer_fired = false;
};

RuleRunner::RuleRunner(std::vector<RuleSpec> rules, ModeSet& modes,
                       const model::ModelLibrary& models, Actions actions)
    : rules_(std::move(rules)), modes_(modes), actions_(std::move(actions)) {
  auto mode_index = [&](const RuleSpec& r, const std::string& name) {
    const std::optional<uint32_t> i = modes_.find(name);
    if (!i) throw std::invalid_argument(where(r) + ": no mode named '" + name + "'");
    return *i;
  };
  auto device = [&](const RuleSpec& r, const std::string& name) {
    if (name != "master" && name != "slave")
      throw std::invalid_argument(where(r) + ": no device named '" + name + "'");
    return name == "slave";
  };
  resolved_.resize(rules_.size());
  for (std::size_t k = 0; k < rules_.size(); ++k) {
    const RuleSpec& spec = rules_[k];
    Rule& r = resolved_[k];
    r.spec = &spec;
    if (spec.actions.empty()) throw std::invalid_argument(where(spec) + ": no action");
    for (const std::string& m : spec.in_modes) r.in_modes.push_back(mode_index(spec, m));
    std::visit(Overloaded{
                   [&](const ButtonEvent& e) {
                     r.slave_device = device(spec, e.device);
                     if (e.bit > 31)
                       throw std::invalid_argument(where(spec) + ": button bit above 31");
                   },
                   [&](const DoneEvent& e) { r.done_mode = mode_index(spec, e.mode); },
                   [&](const TimerEvent&) {},
                   [&](const Condition& c) {
                     if (c.quantity == Quantity::kForce || c.quantity == Quantity::kDistance ||
                         c.quantity == Quantity::kSpeed)
                       r.slave_device = device(spec, c.device);
                     if (c.quantity == Quantity::kDistance) {
                       r.model = models.find(c.model);
                       if (r.model == nullptr)
                         throw std::invalid_argument(where(spec) + ": no model named '" +
                                                     c.model + "'");
                     }
                   },
               },
               spec.trigger);
    for (const Action& a : spec.actions) {
      const SwitchAction* sw = std::get_if<SwitchAction>(&a);
      r.switch_to.push_back(sw != nullptr ? mode_index(spec, sw->mode) : ModeSet::kNone);
    }
  }
  counts_.assign(rules_.size(), 0);
}

RuleRunner::~RuleRunner() = default;

bool RuleRunner::armed(const Rule& r) const noexcept {
  if (r.in_modes.empty()) return true;
  for (uint32_t m : r.in_modes)
    if (m == sample_.mode) return true;
  return false;
}

double RuleRunner::measure(Rule& r) const noexcept {
  const Condition* c = std::get_if<Condition>(&r.spec->trigger);
  if (c == nullptr) return kNaN;
  if (r.slave_device && !sample_.has_slave &&
      (c->quantity == Quantity::kForce || c->quantity == Quantity::kDistance ||
       c->quantity == Quantity::kSpeed))
    return kNaN;
  const Vec3& p = r.slave_device ? sample_.slave_p_W : sample_.master_p_W;
  switch (c->quantity) {
    case Quantity::kForce:
      return (r.slave_device ? sample_.slave_f_W : sample_.master_f_W).norm();
    case Quantity::kSpeed:
      return (r.slave_device ? sample_.slave_v_W : sample_.master_v_W).norm();
    case Quantity::kTime:
      return sample_.t;
    case Quantity::kModeTime:
      return sample_.mode == ModeSet::kNone ? kNaN : sample_.t - sample_.t_mode_entered;
    case Quantity::kDistance: {
      const double q[3] = {p.x(), p.y(), p.z()};
      if (r.model->model_kind() == VFIX_MODEL_CURVE) {
        vfix_curve_point out{};
        out.struct_size = sizeof out;  // the query fills what the struct has room for
        if (r.model->closest_curve(q, &r.cache, &out) != 0) return kNaN;
        return (p - Vec3(out.p_W[0], out.p_W[1], out.p_W[2])).norm();
      }
      vfix_surface_point out{};
      out.struct_size = sizeof out;
      if (r.model->closest_surface(q, &r.cache, &out) != 0) return kNaN;
      return (p - Vec3(out.p_W[0], out.p_W[1], out.p_W[2])).norm();
    }
  }
  return kNaN;
}

bool RuleRunner::triggered(Rule& r, bool is_armed, uint32_t master_presses,
                           uint32_t slave_presses) {
  const Trigger& trigger = r.spec->trigger;
  if (const ButtonEvent* e = std::get_if<ButtonEvent>(&trigger)) {
    const uint32_t presses = r.slave_device ? slave_presses : master_presses;
    return is_armed && ((presses >> e->bit) & 1u) != 0;
  }
  if (const TimerEvent* e = std::get_if<TimerEvent>(&trigger)) {
    if (r.timer_fired || !is_armed || !(sample_.t >= e->t_s)) return false;
    r.timer_fired = true;
    return true;
  }
  // Level triggers (a mode being done, a condition) fire on their rising
  // edge while armed; disarmed, the edge state resets, so a condition that
  // already holds when its mode is entered fires then.
  bool now = false;
  if (const Condition* c = std::get_if<Condition>(&trigger)) {
    now = is_armed && compare(measure(r), c->compare, c->threshold);
  } else {
    now = is_armed && modes_.done(r.done_mode);
  }
  const bool edge = now && !r.was_true;
  r.was_true = now;
  return edge;
}

void RuleRunner::act(uint32_t index, bool* stopped) {
  const RuleSpec& spec = rules_[index];
  const Rule& r = resolved_[index];
  for (std::size_t a = 0; a < spec.actions.size() && !*stopped; ++a) {
    const Action& action = spec.actions[a];
    if (std::holds_alternative<SwitchAction>(action)) {
      modes_.request(r.switch_to[a]);
    } else if (std::holds_alternative<StopAction>(action)) {
      if (actions_.stop) actions_.stop();
      *stopped = true;
    } else if (const UpdateAction* u = std::get_if<UpdateAction>(&action)) {
      std::string error;
      if (!actions_.update) {
        errors_.push_back(where(spec) + ": update(" + u->surface +
                          ") has no model updater in this run");
      } else if (!actions_.update(*u, &error)) {
        errors_.push_back(where(spec) + ": update(" + u->surface + "): " + error);
      }
    }
  }
}

const std::vector<RuleFiring>& RuleRunner::step(Telemetry& telemetry) {
  fired_.clear();
  if (!telemetry.latest(sample_)) return fired_;  // no tick has run yet
  const uint32_t master_presses = telemetry.take_master_presses();
  const uint32_t slave_presses = telemetry.take_slave_presses();
  bool stopped = false;
  for (uint32_t k = 0; k < resolved_.size() && !stopped; ++k) {
    Rule& r = resolved_[k];
    if (!triggered(r, armed(r), master_presses, slave_presses)) continue;
    ++counts_[k];
    fired_.push_back(RuleFiring{k, sample_.t});
    act(k, &stopped);
  }
  return fired_;
}

// ---------------------------------------------------------------------------

struct BehaviorSelection::Impl {
  Impl(RuleRunner& r, Telemetry& t, double p) : runner(r), telemetry(t), period_s(p) {}
  RuleRunner& runner;
  Telemetry& telemetry;
  double period_s;
  std::thread thread;
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> periods{0};
  std::function<void(const std::vector<RuleFiring>&)> on_fired;

  void run() {
    using clock = std::chrono::steady_clock;
    const auto period = std::chrono::duration_cast<clock::duration>(
        std::chrono::duration<double>(period_s));
    auto next = clock::now();
    while (!stop.load(std::memory_order_acquire)) {
      const std::vector<RuleFiring>& fired = runner.step(telemetry);
      if (on_fired && !fired.empty()) on_fired(fired);
      periods.fetch_add(1, std::memory_order_acq_rel);
      // Absolute deadlines: the period does not stretch by the rules' time.
      next += period;
      const auto now = clock::now();
      if (next < now) next = now;
      std::this_thread::sleep_until(next);
    }
  }
};

BehaviorSelection::BehaviorSelection(RuleRunner& runner, Telemetry& telemetry, double period_s)
    : impl_(std::make_unique<Impl>(runner, telemetry, period_s)) {
  if (!(period_s > 0) || !std::isfinite(period_s))
    throw std::invalid_argument("behaviour selection period must be positive");
}

BehaviorSelection::~BehaviorSelection() { stop(); }

void BehaviorSelection::start() {
  if (impl_->thread.joinable()) return;
  impl_->stop.store(false, std::memory_order_release);
  impl_->thread = std::thread([this] { impl_->run(); });
}

void BehaviorSelection::stop() {
  if (!impl_->thread.joinable()) return;
  impl_->stop.store(true, std::memory_order_release);
  impl_->thread.join();
}

void BehaviorSelection::set_on_fired(std::function<void(const std::vector<RuleFiring>&)> on_fired) {
  impl_->on_fired = std::move(on_fired);
}

uint64_t BehaviorSelection::periods() const noexcept {
  return impl_->periods.load(std::memory_order_acquire);
}

}  // namespace vfix
