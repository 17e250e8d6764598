// Fixture expressions to the composition tree of render/composition.hpp:
// fixture names (their node, shared), inline fixture plugin calls (an
// instance each), `a + b` (sum), priority(), gate(), scale(). Children are
// appended to spec.nodes before their parent.
#include <array>
#include <map>
#include <set>

#include "dsl/builtins.hpp"
#include "dsl/plugin_call.hpp"
#include "dsl/text.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::dsl {
namespace {

using Op = CompositionNode::Op;

class FixtureBuilder {
 public:
  FixtureBuilder(Checker& c, const std::string& owner, bool owner_is_fixture, SceneSpec& spec)
      : c_(c), owner_(owner), owner_is_fixture_(owner_is_fixture), spec_(spec) {}

  std::optional<uint32_t> build(const Expr& e, bool top) {
    switch (e.kind) {
      case Expr::Kind::kName: return name(e);
      case Expr::Kind::kSum: {
        CompositionNode n;
        n.op = Op::kSum;
        bool ok = true;
        for (const ExprPtr& item : e.items) {
          const std::optional<uint32_t> child = build(*item, false);
          if (child) n.children.push_back(*child);
          ok = ok && child.has_value();
        }
        if (!ok) return std::nullopt;
        warn_summed_twice(e, n.children);
        return add(std::move(n), e.span);
      }
      case Expr::Kind::kCall:
        if (e.text == "priority") return priority(e);
        if (e.text == "gate") return gate(e);
        if (e.text == "scale") return scale(e);
        return instance(e, top);
      default: {
        const Value v = c_.eval(e);
        if (v.kind != Value::Kind::kBad)
          c_.error(e.span, cat("expected a fixture, got ", describe_value(v)),
                   "a fixture expression is made of fixture names, fixture plugin calls, '+', "
                   "priority(), gate() and scale()");
        return std::nullopt;
      }
    }
  }

 private:
  uint32_t add(CompositionNode n, Span at) {
    n.origin = origin_of(c_.sources(), at);
    spec_.nodes.push_back(std::move(n));
    return static_cast<uint32_t>(spec_.nodes.size() - 1);
  }

  // The fixtures a node may render (a priority's children are alternatives,
  // so each may be among them).
  void leaves_of(uint32_t node, std::set<uint32_t>& out) const {
    const CompositionNode& n = spec_.nodes[node];
    if (n.op == Op::kFixture) {
      out.insert(n.fixture);
      return;
    }
    for (uint32_t c : n.children) leaves_of(c, out);
  }

  // A fixture in two terms of one sum renders twice: its force counts
  // double (`f + f`, `f + (g + f)`, or through a name: `g = f + x`, `g + f`).
  void warn_summed_twice(const Expr& sum, const std::vector<uint32_t>& terms) {
    std::map<uint32_t, std::size_t> first;  // fixture -> the term it was first seen in
    std::set<uint32_t> warned;
    for (std::size_t k = 0; k < terms.size() && k < sum.items.size(); ++k) {
      std::set<uint32_t> leaves;
      leaves_of(terms[k], leaves);
      for (uint32_t f : leaves) {
        const auto [it, fresh] = first.emplace(f, k);
        if (fresh || !warned.insert(f).second) continue;
        const std::string& who = spec_.fixtures[f].name;
        const Expr& was = *sum.items[it->second];
        const Expr& now = *sum.items[k];
        auto term = [&](const Expr& t) {
          return t.kind == Expr::Kind::kName ? cat("'", t.text, "'") : std::string("a term");
        };
        const bool plain = was.kind == Expr::Kind::kName && was.text == who &&
                           now.kind == Expr::Kind::kName && now.text == who;
        c_.warning(now.span,
                   cat("fixture '", who, "' is summed twice",
                       plain ? std::string() : cat(" (in ", term(was), " and ", term(now), ")"),
                       ": its force counts double"),
                   cat("each term of a sum adds its force; name a fixture once in a sum, or "
                       "write scale(", who, ", 2) if double the force is meant"));
      }
    }
  }
  std::optional<uint32_t> name(const Expr& e) {
    Symbol* s = c_.resolve(NameRef{e.text, e.span}, SymKind::kFixture);
    if (s == nullptr) return std::nullopt;
    if (!c_.expect_kind(*s, e.span, SymKind::kFixture, "a fixture expression is made of fixtures"))
      return std::nullopt;
    if (s->poisoned) return std::nullopt;
    return s->index;
  }

  std::optional<uint32_t> instance(const Expr& e, bool top) {
    FixtureSpec f;
    PluginCall how;
    how.kind = VFIX_KIND_FIXTURE;
    if (!bind_plugin_call(c_, e, how, f.plugin)) return std::nullopt;
    if (top && owner_is_fixture_) {
      f.name = owner_;
    } else {
      f.name = cat(owner_, ".", e.text, "#", std::to_string(++counts_[e.text]));
    }
    spec_.fixtures.push_back(std::move(f));
    CompositionNode n;
    n.op = Op::kFixture;
    n.fixture = static_cast<uint32_t>(spec_.fixtures.size() - 1);
    return add(std::move(n), e.span);
  }

  std::optional<uint32_t> priority(const Expr& e) {
    CompositionNode n;
    n.op = Op::kPriority;
    bool ok = true;
    for (const Arg& a : e.args) {
      if (!a.name.empty()) {
        c_.error(a.name_span, "priority() takes fixtures without names",
                 "priority(first, second, ...): the first that gives elements wins");
        ok = false;
        continue;
      }
      const std::optional<uint32_t> child = build(*a.value, false);
      if (child) n.children.push_back(*child);
      ok = ok && child.has_value();
    }
    if (e.args.empty()) {
      c_.error(e.span, "priority() needs at least one fixture",
               "priority(first, second, ...): the first that gives elements wins");
      return std::nullopt;
    }
    if (!ok) return std::nullopt;
    return add(std::move(n), e.span);
  }

  std::optional<uint32_t> child_of(const Expr& e, const Arg* arg) {
    if (arg == nullptr) {
      c_.error(e.span, cat(e.text, "() needs the fixture it applies to"),
               e.text == "gate" ? "gate(fixture, within: 5 mm)" : "scale(fixture, 0.5)");
      return std::nullopt;
    }
    return build(*arg->value, false);
  }

  std::optional<uint32_t> gate(const Expr& e) {
    static constexpr std::array<BuiltinParam, 3> kParams{
        {{"fixture", true}, {"within", false}, {"hysteresis", false}}};
    std::vector<const Arg*> args;
    bool ok = bind_builtin(c_, e, kParams, args);
    const std::optional<uint32_t> child = child_of(e, args[0]);
    CompositionNode n;
    n.op = Op::kGate;
    n.hysteresis_m = 1e-3;
    if (args[1] == nullptr) {
      c_.error(
          e.span, "gate() needs within: <distance>",
          "the fixture acts while the tool is within this distance of it: gate(f, within: 5 mm)");
      ok = false;
    } else if (const std::optional<Amount> q =
                   c_.quantity(*args[1]->value, kLength, "m", "within", "")) {
      if (q->si <= 0) {
        c_.error(args[1]->value->span, cat("within: ", q->text(), " is not a positive distance"));
        ok = false;
      }
      n.distance_m = q->si;
    } else {
      ok = false;
    }
    if (args[2] != nullptr) {
      if (const std::optional<Amount> q =
              c_.quantity(*args[2]->value, kLength, "m", "hysteresis", "")) {
        if (q->si < 0) {
          c_.error(args[2]->value->span, cat("hysteresis: ", q->text(), " is negative"),
                   "the gate lets go beyond within + hysteresis");
          ok = false;
        }
        n.hysteresis_m = q->si;
      } else {
        ok = false;
      }
    }
    if (!child || !ok) return std::nullopt;
    n.children.push_back(*child);
    return add(std::move(n), e.span);
  }

  std::optional<uint32_t> scale(const Expr& e) {
    static constexpr std::array<BuiltinParam, 2> kParams{{{"fixture", true}, {"factor", true}}};
    std::vector<const Arg*> args;
    bool ok = bind_builtin(c_, e, kParams, args);
    const std::optional<uint32_t> child = child_of(e, args[0]);
    CompositionNode n;
    n.op = Op::kScale;
    if (args[1] == nullptr) {
      if (args[0] != nullptr) {
        c_.error(e.span, "scale() needs a factor", "scale(fixture, 0.5): the forces times 0.5");
        ok = false;
      }
    } else if (const std::optional<Amount> q =
                   c_.quantity(*args[1]->value, kDimensionless, "", "scale()'s factor", "")) {
      if (q->si < 0 || q->si > 10) {
        c_.error(args[1]->value->span, cat("scale()'s factor ", q->text(), " is outside [0, 10]"));
        ok = false;
      }
      n.factor = q->si;
    } else {
      ok = false;
    }
    if (!child || !ok) return std::nullopt;
    n.children.push_back(*child);
    return add(std::move(n), e.span);
  }

  Checker& c_;
  const std::string& owner_;
  bool owner_is_fixture_;
  SceneSpec& spec_;
  std::map<std::string, uint32_t> counts_;
};

}  // namespace

std::optional<uint32_t> compile_fixture_expr(Checker& c, const Expr& e, const std::string& owner,
                                             bool owner_is_fixture, SceneSpec& spec) {
  return FixtureBuilder(c, owner, owner_is_fixture, spec).build(e, true);
}

}  // namespace vfix::dsl
