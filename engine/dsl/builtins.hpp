// The language's own functions, each compiled into its piece of the spec:
//   mesh(), curve()                    model_builtins.cpp
//   priority(), gate(), scale(), +     fixture_expr.cpp (the composition tree)
//   triggers and actions of rules      rule_builtins.cpp
// and what they share (builtin_args.cpp): binding a builtin's arguments,
// naming modes and devices.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dsl/checker.hpp"

namespace vfix {
struct SurfaceSpec;
struct CurveSpec;
struct SceneSpec;
struct RuleSpec;
}  // namespace vfix

namespace vfix::dsl {

struct BuiltinParam {
  std::string_view name;
  bool positional;  // may be given without its name, in this order
};

// `call`'s arguments to `params` (out[i]: the argument of params[i], or
// null). False after reporting unknown, repeated or surplus arguments.
bool bind_builtin(Checker& c, const Expr& call, std::span<const BuiltinParam> params,
                  std::vector<const Arg*>& out);

// A mode named by `start`, a rule's `in`, done(), an action or from: —
// modes may be named before their definition. `where` completes "... needs
// a mode" ("start", "an action").
bool resolve_mode(Checker& c, const NameRef& name, const std::string& where);
// `master` or `slave`, defined as a device.
Symbol* resolve_device(Checker& c, const Expr& e, const std::string& where);

// A bare identifier out of `choices` (`backend: embree`, `fit: spline`,
// `method: surface`): the language's way of naming one of a fixed set.
// Reports a quoted name, another kind of value, or an unknown name (with
// the nearest choice) under `what`.
std::optional<std::string> choice(Checker& c, const Expr& e, const std::string& what,
                                  const std::vector<std::string_view>& choices);

// A bare unit symbol (`units: mm`) that must be a length.
std::optional<std::pair<double, std::string>> length_unit(Checker& c, const Expr& e,
                                                          const std::string& fn);

bool compile_mesh(Checker& c, const Expr& call, SurfaceSpec& out);
bool compile_curve(Checker& c, const Expr& call, CurveSpec& out);
// scan_plan("region.csv", units: mm, spacing: 2 mm): the raster covering
// the region the CSV's start and via points enclose (explore/scan_plan.hpp).
bool compile_scan_plan(Checker& c, const Expr& call, CurveSpec& out);

// The node of `e` in spec.nodes (children added first). `owner` is the
// fixture or mode the expression belongs to; inline plugin calls become
// instances named "<owner>.<plugin>#k", except the whole right-hand side
// of `fixture NAME = plugin(...)`, named NAME (`owner_is_fixture`).
std::optional<uint32_t> compile_fixture_expr(Checker& c, const Expr& e, const std::string& owner,
                                             bool owner_is_fixture, SceneSpec& spec);

bool compile_rule(Checker& c, const Stmt& s, RuleSpec& out);

// pedal("coag")'s argument: the pedal's button bit on the master (VFIX_BUTTON_*).
bool pedal_bit(Checker& c, const Expr& e, uint32_t& bit);

}  // namespace vfix::dsl
