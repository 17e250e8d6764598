// What each fixture did over a run, for the report (issue 21): the ticks
// each fixture leaf was engaged (returned an element), the force it
// rendered, how often each priority chose each child; and the warnings a
// user needs when a priority's child starves the ones after it (a fixture
// that returns an element, often an inert one, where it does not apply).
//
// Gathered from a TeleopScene after its loop has joined, summed over a
// session's scene generations by fixture name and priority text. [main]
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/teleop_scene.hpp"

namespace vfix {

struct FixtureActivity {
  struct Fixture {
    std::string name;  // the leaf's label: the script's fixture name
    FixtureStats stats;
  };
  struct Priority {
    std::string text;                   // "priority(on_path, on_surface)"
    std::vector<std::string> children;  // each child's text, in order
    uint64_t evaluations = 0;           // ticks it was evaluated
    std::vector<uint64_t> chosen;       // per child: ticks it was chosen
    std::vector<uint64_t> chosen_inert; // per child: of those, ticks its elements were all inert
  };
  uint64_t ticks = 0;  // the scenes' ticks
  std::vector<Fixture> fixtures;
  std::vector<Priority> priorities;
};

// [main, after the scene's loop] The scene's fixture leaves and priorities.
FixtureActivity fixture_activity(const TeleopScene& scene);

// [main, while the scene's loop runs] Its priorities as fixture_activity
// gives them, from the counters so far (Composition's *_now readers; ticks
// and fixtures are left empty): the live view's starvation warning.
FixtureActivity priority_activity_now(const TeleopScene& scene);

// [main] Adds a generation's activity to a session's: a fixture or a
// priority seen before (same name, same text) adds up, a new one is appended.
void accumulate(FixtureActivity& total, const FixtureActivity& next);

// A priority child chosen on at least this share of the priority's ticks,
// while a child after it never was, starves it.
constexpr double kStarvingShare = 0.99;

// [main] One line per problem, without a "warning: " prefix:
//  - a priority child chosen on (nearly) every tick while a later child was
//    never chosen;
//  - a priority child (not the last) chosen with inert elements (every gain
//    and bias zero): it rendered no force and still kept the later ones out.
// `keys`, if given, gets one key per line that stays the same while the
// line's figures change ("priority(a, b)|a|starves", "...|inert"): the
// live view warns once per key.
std::vector<std::string> fixture_warnings(const FixtureActivity& activity,
                                          std::vector<std::string>* keys = nullptr);

// "100 %", "99.9 %", "0 %": a share of ticks as the report prints it.
std::string percent_text(uint64_t part, uint64_t whole);

}  // namespace vfix
