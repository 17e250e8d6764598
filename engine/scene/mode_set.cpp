#include "scene/mode_set.hpp"

#include "plugin/behavior_instance.hpp"

#include <cmath>
#include <stdexcept>

namespace vfix {

ModeSet::ModeSet(double ramp_time_s) : ramp_time_s_(ramp_time_s) {
  if (!(ramp_time_s > 0) || !std::isfinite(ramp_time_s))
    throw std::invalid_argument("mode ramp time must be a positive number of seconds");
}

std::optional<uint32_t> ModeSet::add(std::string name, BehaviorInstance& behavior,
                                     std::string* error) {
  return add(std::move(name), behavior, kSceneFixtures, error);
}

std::optional<uint32_t> ModeSet::add(std::string name, BehaviorInstance& behavior,
                                     uint32_t fixtures, std::string* error) {
  if (find(name)) {
    if (error) *error = "mode '" + name + "' is defined twice";
    return std::nullopt;
  }
  if (modes_.size() >= kMaxModes) {
    if (error) *error = "more than " + std::to_string(kMaxModes) + " modes";
    return std::nullopt;
  }
  modes_.push_back(Mode{std::move(name), &behavior, fixtures});
  return static_cast<uint32_t>(modes_.size() - 1);
}

std::optional<uint32_t> ModeSet::find(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < modes_.size(); ++i)
    if (modes_[i].name == name) return static_cast<uint32_t>(i);
  return std::nullopt;
}

bool ModeSet::request(uint32_t index) noexcept {
  if (index >= modes_.size()) return false;
  requested_.store(index, std::memory_order_release);
  return true;
}

bool ModeSet::request(std::string_view name) noexcept {
  const std::optional<uint32_t> i = find(name);
  return i && request(*i);
}

void ModeSet::publish_active(uint32_t index) noexcept {
  if (active_.load(std::memory_order_relaxed) != index && index != kNone)
    switches_.fetch_add(1, std::memory_order_acq_rel);
  active_.store(index, std::memory_order_release);
}

void ModeSet::publish_done(uint32_t index, bool done) noexcept {
  if (index >= kMaxModes) return;
  const uint64_t bit = uint64_t{1} << index;
  if (done) {
    done_.fetch_or(bit, std::memory_order_acq_rel);
  } else {
    done_.fetch_and(~bit, std::memory_order_acq_rel);
  }
}

}  // namespace vfix
