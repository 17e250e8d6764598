#include "scene/fixture_activity.hpp"

#include <algorithm>
#include <cstdio>

namespace vfix {

namespace {

std::string quoted_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " and " : ", ";
    s += "'" + names[i] + "'";
  }
  return s;
}

// A priority as the report names it: its text and its children's.
FixtureActivity::Priority described_priority(const render::Composition& c,
                                             render::Composition::NodeId id) {
  FixtureActivity::Priority p;
  p.text = c.describe(id);
  for (const render::Composition::NodeId child : c.children(id))
    p.children.push_back(c.describe(child));
  return p;
}

}  // namespace

std::string percent_text(uint64_t part, uint64_t whole) {
  if (whole == 0 || part == 0) return "0 %";
  if (part >= whole) return "100 %";
  // Never rounded to 100 % or 0 % when it is not: "99.9 %" says "not every".
  const double p = 100.0 * static_cast<double>(part) / static_cast<double>(whole);
  char buf[32];
  if (p >= 99.9)
    std::snprintf(buf, sizeof buf, "%.2f %%", std::min(p, 99.99));
  else if (p < 0.1)
    std::snprintf(buf, sizeof buf, "%.2f %%", std::max(p, 0.01));
  else
    std::snprintf(buf, sizeof buf, "%.1f %%", p);
  return buf;
}

FixtureActivity fixture_activity(const TeleopScene& scene) {
  FixtureActivity a;
  a.ticks = scene.stats().ticks;
  const render::Composition& c = scene.composition();
  const auto stats = scene.fixture_stats();
  for (uint32_t l = 0; l < c.leaf_count() && l < stats.size(); ++l) {
    const std::string& label = c.leaf_label(l);
    FixtureActivity::Fixture f{label.empty() ? "leaf " + std::to_string(l) : label, stats[l]};
    a.fixtures.push_back(std::move(f));
  }
  for (uint32_t i = 0; i < c.priority_count(); ++i) {
    const render::Composition::NodeId id = c.priority_node(i);
    FixtureActivity::Priority p = described_priority(c, id);
    p.evaluations = c.priority_evaluations(id);
    const auto chosen = c.priority_chosen(id);
    const auto inert = c.priority_chosen_inert(id);
    p.chosen.assign(chosen.begin(), chosen.end());
    p.chosen_inert.assign(inert.begin(), inert.end());
    a.priorities.push_back(std::move(p));
  }
  return a;
}

FixtureActivity priority_activity_now(const TeleopScene& scene) {
  FixtureActivity a;
  const render::Composition& c = scene.composition();
  for (uint32_t i = 0; i < c.priority_count(); ++i) {
    const render::Composition::NodeId id = c.priority_node(i);
    FixtureActivity::Priority p = described_priority(c, id);
    // The choices first, then the evaluations they belong to: each choice
    // follows its evaluation, so no share comes out above 100 %.
    for (uint32_t k = 0; k < p.children.size(); ++k) {
      p.chosen.push_back(c.priority_chosen_now(id, k));
      p.chosen_inert.push_back(c.priority_chosen_now(id, k, true));
    }
    p.evaluations = c.priority_evaluations_now(id);
    uint64_t sum = 0;
    for (const uint64_t n : p.chosen) sum += n;
    p.evaluations = std::max(p.evaluations, sum);
    a.priorities.push_back(std::move(p));
  }
  return a;
}

void accumulate(FixtureActivity& total, const FixtureActivity& next) {
  total.ticks += next.ticks;
  for (const FixtureActivity::Fixture& f : next.fixtures) {
    auto it = std::find_if(total.fixtures.begin(), total.fixtures.end(),
                           [&](const FixtureActivity::Fixture& t) { return t.name == f.name; });
    if (it == total.fixtures.end()) {
      total.fixtures.push_back(f);
      continue;
    }
    FixtureStats& s = it->stats;
    s.active_ticks += f.stats.active_ticks;
    s.chosen_ticks += f.stats.chosen_ticks;
    s.inert_ticks += f.stats.inert_ticks;
    s.force_sum += f.stats.force_sum;
    s.force_max = std::max(s.force_max, f.stats.force_max);
  }
  for (const FixtureActivity::Priority& p : next.priorities) {
    auto it = std::find_if(total.priorities.begin(), total.priorities.end(),
                           [&](const FixtureActivity::Priority& t) {
                             return t.text == p.text && t.children.size() == p.children.size();
                           });
    if (it == total.priorities.end()) {
      total.priorities.push_back(p);
      continue;
    }
    it->evaluations += p.evaluations;
    for (std::size_t c = 0; c < p.children.size(); ++c) {
      it->chosen[c] += p.chosen[c];
      it->chosen_inert[c] += p.chosen_inert[c];
    }
  }
}

std::vector<std::string> fixture_warnings(const FixtureActivity& activity,
                                          std::vector<std::string>* keys) {
  std::vector<std::string> out;
  for (const FixtureActivity::Priority& p : activity.priorities) {
    if (p.evaluations == 0) continue;
    const std::size_t n = p.children.size();
    // The last child starves nobody: only the ones with children after them.
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const std::string& who = p.children[i];
      const double share = static_cast<double>(p.chosen[i]) / static_cast<double>(p.evaluations);
      std::vector<std::string> starved;
      for (std::size_t j = i + 1; j < n; ++j)
        if (p.chosen[j] == 0) starved.push_back(p.children[j]);
      if (share >= kStarvingShare && !starved.empty()) {
        out.push_back(p.text + ": '" + who + "' was chosen on " +
                      percent_text(p.chosen[i], p.evaluations) + " of ticks, so " +
                      quoted_list(starved) + " never" +
                      " rendered. Is '" + who +
                      "' returning an element outside its region? A fixture that does not "
                      "apply returns no element.");
        if (keys != nullptr) keys->push_back(p.text + "|" + who + "|starves");
      }
      if (p.chosen_inert[i] > 0) {
        out.push_back(p.text + ": '" + who + "' was chosen with inert elements (every gain " +
                      "and bias zero) on " + std::to_string(p.chosen_inert[i]) + " ticks (" +
                      percent_text(p.chosen_inert[i], p.evaluations) +
                      "): there it rendered no force and kept " +
                      quoted_list(std::vector<std::string>(p.children.begin() +
                                                           static_cast<std::ptrdiff_t>(i) + 1,
                                                           p.children.end())) +
                      " from rendering. Where it does not apply, a fixture returns no element, "
                      "not an inert one.");
        if (keys != nullptr) keys->push_back(p.text + "|" + who + "|inert");
      }
    }
  }
  return out;
}

}  // namespace vfix
