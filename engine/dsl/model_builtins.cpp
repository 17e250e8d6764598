// mesh() and curve(): a file, the unit its numbers are in (required: mesh
// and CSV files carry none), and how to load it.
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/regular_file.hpp"
#include "dsl/builtins.hpp"
#include "dsl/loader.hpp"
#include "dsl/plugin_call.hpp"
#include "dsl/text.hpp"
#include "plugin/suggest.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::dsl {

std::optional<std::string> choice(Checker& c, const Expr& e, const std::string& what,
                                  const std::vector<std::string_view>& choices) {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) list += i + 1 == choices.size() ? " or " : ", ";
    list += choices[i];
  }
  if (e.kind == Expr::Kind::kString) {
    c.error(e.span, cat(what, " is written without quotes"), cat("write ", what, ": ", e.text));
    return std::nullopt;
  }
  if (e.kind != Expr::Kind::kName) {
    const Value v = c.eval(e);
    if (v.kind != Value::Kind::kBad)
      c.error(e.span, cat(what, " expects ", list, ", got ", describe_value(v)));
    return std::nullopt;
  }
  for (std::string_view ch : choices)
    if (ch == e.text) return e.text;
  const std::vector<std::string> near =
      e.text.size() <= 64 ? plugin::suggest_names(e.text, choices) : std::vector<std::string>{};
  c.error(e.span, cat("unknown ", what, " '", e.text, "'"),
          near.empty() ? cat(what, " is ", list) : cat("did you mean '", near[0], "'?"));
  return std::nullopt;
}

namespace {

// The file argument: a string (or a constant holding one), relative to the
// file of the statement.
std::optional<std::filesystem::path> file_path(Checker& c, const Arg* arg, const Expr& call) {
  if (arg == nullptr) {
    c.error(call.name_span, cat(call.text, "() needs the file to read"),
            cat(call.text, "(\"path/to/file\", units: mm)"));
    return std::nullopt;
  }
  const Value v = c.eval(*arg->value);
  if (v.kind == Value::Kind::kBad) return std::nullopt;
  if (v.kind != Value::Kind::kString) {
    c.error(arg->value->span,
            cat(call.text, "() expects a file name in quotes, got ", describe_value(v)));
    return std::nullopt;
  }
  if (v.text.empty() || v.text.find('\0') != std::string::npos) {
    c.error(arg->value->span, "not a file name", "a path is non-empty text without NUL characters");
    return std::nullopt;
  }
  std::filesystem::path path = relative_to(c.sources()[c.current_file()], v.text);
  if (c.check_files()) {
    // Checked here so that `vfix check` says it, at the string, instead of
    // `vfix run` failing after the plugins are loaded. Reading is the
    // loader's job (and its errors name the line or byte).
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) {
      c.error(arg->value->span, cat("cannot read '", v.text, "': no such file"),
              cat("looked for ", path.string()));
      return std::nullopt;
    }
    // Opened as the loader will open it: a FIFO or a device is refused
    // before the open (core/regular_file.hpp), so that this check cannot
    // hang either.
    FileError fe;
    if (!open_regular_file(path, &fe)) {
      c.error(arg->value->span,
              cat("cannot read '", v.text, "': ",
                  fe.code != 0 ? std::string(std::strerror(fe.code)) : cat("it ", fe.message)),
              cat(fe.code != 0 ? "looked for " : "a mesh or curve is read from a regular file: ",
                  path.string()));
      return std::nullopt;
    }
  }
  return path;
}

bool units_argument(Checker& c, const Arg* arg, const Expr& call, double& metres,
                    std::string& name) {
  if (arg == nullptr) {
    c.error(call.name_span, cat(call.text, "() needs units"),
            cat("a ", call.text == "mesh" ? "mesh" : "curve",
                " file carries no unit: say which, e.g. units: mm"));
    return false;
  }
  const std::optional<std::pair<double, std::string>> u =
      length_unit(c, *arg->value, cat(call.text, "()"));
  if (!u) return false;
  metres = u->first;
  name = u->second;
  return true;
}

}  // namespace

std::optional<std::pair<double, std::string>> length_unit(Checker& c, const Expr& e,
                                                          const std::string& fn) {
  if (e.kind == Expr::Kind::kString) {
    c.error(e.span, "a unit is written without quotes", cat("write units: ", e.text));
    return std::nullopt;
  }
  if (e.kind != Expr::Kind::kName) {
    const Value v = c.eval(e);
    if (v.kind != Value::Kind::kBad)
      c.error(e.span, cat(fn, " expects a length unit such as mm, got ", describe_value(v)),
              "a unit is written bare: units: mm");
    return std::nullopt;
  }
  UnitText t;
  t.text = e.text;
  t.span = e.span;
  t.pieces.emplace_back(0, e.span);
  const std::optional<units::Unit> u = c.parse_unit(t);
  if (!u) return std::nullopt;
  if (u->dim != kLength) {
    c.error(e.span,
            cat(fn, " expects a length unit, got ", units::describe(u->dim), " (", e.text, ")"),
            "the unit the file's coordinates are in: mm, m, um ...");
    return std::nullopt;
  }
  return std::make_pair(u->scale, e.text);
}

bool compile_mesh(Checker& c, const Expr& call, SurfaceSpec& out) {
  static constexpr std::array<BuiltinParam, 3> kParams{
      {{"path", true}, {"units", false}, {"backend", false}}};
  std::vector<const Arg*> args;
  bool ok = bind_builtin(c, call, kParams, args);
  out.origin = origin_of(c.sources(), call.name_span);
  if (std::optional<std::filesystem::path> p = file_path(c, args[0], call)) {
    out.source.path = std::move(*p);
  } else {
    ok = false;
  }
  ok = units_argument(c, args[1], call, out.source.metres_per_unit, out.source.units_name) && ok;
  if (args[2] != nullptr) {
    if (const std::optional<std::string> b =
            choice(c, *args[2]->value, "backend", {"vfix", "embree", "cgal"})) {
      model::parse_backend(*b, out.source.backend);
    } else {
      ok = false;
    }
  }
  return ok;
}

namespace {

// What curve() and scan_plan() share: the call bound against `params`
// (the file first, its units second), the origin, the file and the unit.
template <std::size_t N>
bool curve_file(Checker& c, const Expr& call, const std::array<BuiltinParam, N>& params,
                std::vector<const Arg*>& args, CurveSpec& out) {
  bool ok = bind_builtin(c, call, params, args);
  out.origin = origin_of(c.sources(), call.name_span);
  if (std::optional<std::filesystem::path> p = file_path(c, args[0], call)) {
    out.source.path = std::move(*p);
  } else {
    ok = false;
  }
  std::string unit_name;
  return units_argument(c, args[1], call, out.source.metres_per_unit, unit_name) && ok;
}

}  // namespace

bool compile_curve(Checker& c, const Expr& call, CurveSpec& out) {
  static constexpr std::array<BuiltinParam, 5> kParams{
      {{"path", true}, {"units", false}, {"on", false}, {"fit", false}, {"order", false}}};
  std::vector<const Arg*> args;
  bool ok = curve_file(c, call, kParams, args, out);
  if (const Arg* on = args[2]) {
    const Expr& e = *on->value;
    if (e.kind != Expr::Kind::kName) {
      const Value v = c.eval(e);
      if (v.kind != Value::Kind::kBad)
        c.error(e.span, cat("on: expects a surface model, got ", describe_value(v)));
      ok = false;
    } else if (Symbol* s = c.resolve(NameRef{e.text, e.span}, SymKind::kSurface)) {
      if (!c.expect_kind(*s, e.span, SymKind::kSurface, "on: expects a surface model")) {
        ok = false;
      } else {
        out.source.on_surface = s->name;
        ok = ok && !s->poisoned;
      }
    } else {
      ok = false;
    }
  }
  if (args[3] != nullptr) {
    const std::optional<std::string> f =
        choice(c, *args[3]->value, "fit", {"spline", "bernstein", "polyline"});
    if (!f) {
      ok = false;
    } else if (*f == "spline") {
      out.source.fit = model::CurveFit::kSpline;
    } else if (*f == "bernstein") {
      out.source.fit = model::CurveFit::kBernstein;
    } else {
      out.source.fit = model::CurveFit::kPolyline;
    }
  }
  if (args[4] != nullptr) {
    const std::optional<Amount> q = c.quantity(*args[4]->value, kDimensionless, "", "order",
                                               "the Bernstein polynomial's order");
    if (!q) {
      ok = false;
    } else if (std::floor(q->si) != q->si || q->si < 1 || q->si > 30) {
      c.error(args[4]->value->span,
              cat("order: expected a whole number from 1 to 30, got ", q->text()),
              "the Bernstein polynomial's order (the paper's is 10)");
      ok = false;
    } else {
      out.source.bernstein_order = static_cast<int>(q->si);
    }
  }
  return ok;
}

bool compile_scan_plan(Checker& c, const Expr& call, CurveSpec& out) {
  static constexpr std::array<BuiltinParam, 4> kParams{
      {{"path", true}, {"units", false}, {"spacing", false}, {"direction", false}}};
  std::vector<const Arg*> args;
  bool ok = curve_file(c, call, kParams, args, out);
  out.source.fit = model::CurveFit::kPolyline;
  if (args[2] == nullptr) {
    c.error(call.span, "scan_plan() needs spacing: the distance between raster lines",
            "scan_plan(\"region.csv\", units: mm, spacing: 2 mm)");
    return false;
  }
  const std::optional<Amount> q =
      c.quantity(*args[2]->value, kLength, "m", "spacing", "the distance between raster lines");
  if (!q) return false;
  if (!(q->si >= 1e-4 && q->si <= 0.05)) {
    c.error(args[2]->value->span, cat("spacing: expected 0.1 mm to 50 mm, got ", q->text()),
            "the distance between raster lines (the paper's probe is 6 mm across)");
    return false;
  }
  out.plan.spacing = q->si;
  if (const Arg* d = args[3]) {
    const Expr& e = *d->value;
    if (e.kind == Expr::Kind::kString) {
      if (e.text != "shortest") {
        c.error(e.span, cat("direction: expected an angle or \"shortest\", got \"", e.text, "\""),
                "direction: 30 deg (the lines' direction from +x), or \"shortest\" (the "
                "direction of the shortest path, found by NLopt)");
        return false;
      }
      out.plan.shortest = true;
    } else {
      static constexpr units::Dimension kAngle{0, 0, 0, 1};
      const std::optional<Amount> a =
          c.quantity(e, kAngle, "rad", "direction", "the lines' direction from +x");
      if (!a) return false;
      out.plan.direction = a->si;
    }
  }
  return ok;
}

}  // namespace vfix::dsl
