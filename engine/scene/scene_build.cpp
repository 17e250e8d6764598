#include "scene/scene_build.hpp"

#include <algorithm>
#include <stdexcept>

#include "scene/rules.hpp"
#include "scene/telemetry.hpp"

namespace vfix {

namespace {

// A fixture instance as a composition leaf.
uint32_t evaluate_leaf(void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                          uint32_t capacity) noexcept {
  return static_cast<plugin::FixtureInstance*>(self)->evaluate(in, out, capacity);
}

std::string op_name(CompositionNode::Op op) {
  switch (op) {
    case CompositionNode::Op::kFixture: return "fixture";
    case CompositionNode::Op::kSum: return "sum";
    case CompositionNode::Op::kGate: return "gate";
    case CompositionNode::Op::kPriority: return "priority";
    case CompositionNode::Op::kScale: return "scale";
  }
  return "node";
}

}  // namespace

SceneGeneration::~SceneGeneration() = default;

std::vector<SceneGeneration::InstanceRt> SceneGeneration::rt_counts() const {
  return instance_rt(false);
}

std::vector<SceneGeneration::InstanceRt> SceneGeneration::rt_counts_now() const {
  return instance_rt(true);
}

std::vector<SceneGeneration::InstanceRt> SceneGeneration::instance_rt(bool now) const {
  // plugins_ lists the fixtures and then the behaviours in the order the
  // instances were made (build_fixtures, build_modes).
  std::vector<InstanceRt> out;
  std::size_t f = 0, b = 0;
  for (const BuiltPlugin& p : plugins_) {
    if (p.role == "fixture" && f < fixtures_.size()) {
      const plugin::FixtureInstance& i = fixtures_[f++];
      out.push_back({&p, now ? i.rt_counts_now() : i.rt_counts()});
    } else if (p.role == "behavior" && b < behaviors_.size()) {
      const plugin::BehaviorInstance& i = behaviors_[b++];
      out.push_back({&p, now ? i.rt_counts_now() : i.rt_counts()});
    }
  }
  return out;
}

bool SceneGeneration::build_fixtures(const SceneSpec& spec, const plugin::Registry& registry,
                                     BuildError* error) {
  for (const FixtureSpec& f : spec.fixtures) {
    const std::string who = "fixture " + f.name;
    auto resolved = resolve_plugin(registry, VFIX_KIND_FIXTURE, f.plugin, who, error);
    if (!resolved) return false;
    std::string why;
    auto inst = plugin::FixtureInstance::create(*resolved->entry, resolved->params,
                                                models_->host, &why);
    if (!inst)
      return build_failed(error, BuildError::Kind::kInvalid, f.plugin.origin, who + ": " + why);
    fixtures_.push_back(std::move(*inst));
    plugins_.push_back(BuiltPlugin{"fixture", f.name, f.plugin.plugin,
                                   resolved->entry->desc->version, f.plugin.origin});
  }
  return true;
}

bool SceneGeneration::build_composition(const SceneSpec& spec, BuildError* error) {
  // The element room: every leaf may return what its fixture declares, and
  // no node returns more than its children together, so the sum over the
  // leaves bounds any subtree a mode renders.
  uint32_t room = 0;
  node_ids_.reserve(spec.nodes.size());
  for (uint32_t i = 0; i < spec.nodes.size(); ++i) {
    const CompositionNode& n = spec.nodes[i];
    auto refuse = [&](const std::string& why) {
      return build_failed(error, BuildError::Kind::kInvalid, n.origin,
                          op_name(n.op) + " node " + std::to_string(i) + ": " + why);
    };
    std::vector<render::Composition::NodeId> children;
    for (uint32_t c : n.children) {
      // Children before parents: the builder then never needs a second pass.
      if (c >= i) return refuse("child " + std::to_string(c) + " does not come before it");
      children.push_back(node_ids_[c]);
    }
    try {
      switch (n.op) {
        case CompositionNode::Op::kFixture: {
          if (n.fixture >= fixtures_.size())
            return refuse("names fixture " + std::to_string(n.fixture) + " of " +
                          std::to_string(fixtures_.size()));
          plugin::FixtureInstance& f = fixtures_[n.fixture];
          const uint32_t declared = f.info().max_elements;
          room += declared > 0 ? declared : SceneOptions{}.max_elements_per_fixture;
          node_ids_.push_back(composition_.leaf(render::ElementSource{&f, &evaluate_leaf},
                                                spec.fixtures[n.fixture].name));
          break;
        }
        case CompositionNode::Op::kSum:
          node_ids_.push_back(composition_.sum(std::move(children)));
          break;
        case CompositionNode::Op::kPriority:
          node_ids_.push_back(composition_.priority(std::move(children)));
          break;
        case CompositionNode::Op::kGate:
          if (children.size() != 1) return refuse("needs exactly one child");
          node_ids_.push_back(composition_.gate(children[0], n.distance_m, n.hysteresis_m));
          break;
        case CompositionNode::Op::kScale:
          if (children.size() != 1) return refuse("needs exactly one child");
          node_ids_.push_back(composition_.scale(children[0], n.factor));
          break;
        default:
          return refuse("unknown operation");
      }
    } catch (const std::invalid_argument& e) {
      return refuse(e.what());
    }
  }
  max_elements_ = std::max<uint32_t>(1, room);
  return true;
}

bool SceneGeneration::build_modes(const SceneSpec& spec, const plugin::Registry& registry,
                                  bool has_slave, BuildError* error) {
  if (spec.modes.empty()) return true;
  try {
    modes_ = std::make_unique<ModeSet>(spec.ramp_s);
  } catch (const std::invalid_argument& e) {
    return build_failed(error, BuildError::Kind::kInvalid, std::string("ramp: ") + e.what());
  }
  for (const ModeSpec& m : spec.modes) {
    const std::string who = "mode " + m.name;
    auto refuse = [&](const std::string& why) {
      return build_failed(error, BuildError::Kind::kInvalid, m.plugin.origin, who + ": " + why);
    };
    auto resolved = resolve_plugin(registry, VFIX_KIND_BEHAVIOR, m.plugin, who, error);
    if (!resolved) return false;
    std::string why;
    auto inst = plugin::BehaviorInstance::create(*resolved->entry, resolved->params,
                                                 models_->host, &why);
    if (!inst) return refuse(why);
    if ((inst->info().flags & VFIX_BEHAVIOR_NEEDS_SLAVE) != 0 && !has_slave)
      return refuse("behavior '" + m.plugin.plugin + "' needs a slave, and the scene has none");
    uint32_t fixtures = ModeSet::kNoFixtures;
    if (m.fixtures) {
      if (*m.fixtures >= node_ids_.size())
        return refuse("its fixtures name node " + std::to_string(*m.fixtures) + " of " +
                      std::to_string(node_ids_.size()));
      fixtures = node_ids_[*m.fixtures];
    }
    behaviors_.push_back(std::move(*inst));
    if (!modes_->add(m.name, behaviors_.back(), fixtures, &why)) return refuse(why);
    plugins_.push_back(BuiltPlugin{"behavior", m.name, m.plugin.plugin,
                                   resolved->entry->desc->version, m.plugin.origin});
  }
  if (!spec.start_mode.empty() && !modes_->request(spec.start_mode))
    return build_failed(error, BuildError::Kind::kInvalid,
                        "start mode '" + spec.start_mode + "' is not a mode of the scene");
  return true;
}

std::unique_ptr<SceneGeneration> SceneGeneration::build(const SceneSpec& spec,
                                                        const plugin::Registry& registry,
                                                        SceneDevices& devices,
                                                        std::shared_ptr<SceneModels> models,
                                                        Telemetry* telemetry, BuildError* error) {
  if (!models) {
    build_failed(error, BuildError::Kind::kInvalid, "no models given to build the scene on");
    return nullptr;
  }
  std::unique_ptr<SceneGeneration> g(new SceneGeneration());
  g->models_ = std::move(models);
  g->plugins_ = devices.plugins();
  if (!g->build_fixtures(spec, registry, error) || !g->build_composition(spec, error) ||
      !g->build_modes(spec, registry, devices.slave() != nullptr, error))
    return nullptr;

  SceneOptions options;
  options.watchdog_s = spec.watchdog_s;
  options.max_elements = g->max_elements_;
  g->scene_ = std::make_unique<TeleopScene>(devices.master(), devices.slave(), g->composition_,
                                            options);
  if (g->modes_) g->scene_->set_modes(g->modes_.get());
  g->scene_->set_telemetry(telemetry);
  return g;
}

namespace {

// The rules as the run resolves them (RuleRunner's constructor): a rule
// without modes to switch, or a name that does not resolve, is refused
// here, at prepare time, with the rule's origin.
bool check_rules(const SceneSpec& spec, SceneGeneration& g, BuildError* error) {
  if (spec.rules.empty()) return true;
  if (g.modes() == nullptr)
    return build_failed(error, BuildError::Kind::kInvalid, spec.rules.front().origin,
                        "a rule needs modes, and the scene has none");
  try {
    RuleRunner resolved(spec.rules, *g.modes(), g.models(), RuleRunner::Actions{});
  } catch (const std::invalid_argument& e) {
    return build_failed(error, BuildError::Kind::kInvalid, e.what());
  }
  return true;
}

}  // namespace

std::optional<PreparedScene> prepare_scene(const SceneSpec& spec, const plugin::Registry& registry,
                                           Telemetry* telemetry, BuildError* error,
                                           guard::GuardClient* guard) {
  std::shared_ptr<SceneModels> models = load_models(spec, error);
  if (!models) return std::nullopt;
  models->host.set_guard(guard);
  PreparedScene prepared;
  prepared.devices = SceneDevices::create(spec, registry, models, error);
  if (!prepared.devices) return std::nullopt;
  prepared.generation = SceneGeneration::build(spec, registry, *prepared.devices,
                                               std::move(models), telemetry, error);
  if (!prepared.generation || !check_rules(spec, *prepared.generation, error))
    return std::nullopt;
  return prepared;
}

bool open_scene(PreparedScene& scene, BuildError* error) {
  return scene.devices->configure(error);
}

std::optional<BuiltScene> build_scene(const SceneSpec& spec, const plugin::Registry& registry,
                                      Telemetry* telemetry, BuildError* error,
                                      guard::GuardClient* guard) {
  std::optional<PreparedScene> built = prepare_scene(spec, registry, telemetry, error, guard);
  if (!built || !open_scene(*built, error)) return std::nullopt;
  return built;
}

}  // namespace vfix
