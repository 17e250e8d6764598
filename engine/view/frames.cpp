#include "view/frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "core/version.hpp"
#include "model/model.hpp"
#include "model/model_library.hpp"
#include "plugin/names.hpp"
#include "render/algorithm1.hpp"
#include "render/composition.hpp"
#include "scene/mode_set.hpp"
#include "scene/scene_build.hpp"
#include "view/display_mesh.hpp"
#include "scene/scene_spec.hpp"

namespace vfix::view {

using nlohmann::json;

namespace {

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
json arr(const double* a, int n) {
  json j = json::array();
  for (int i = 0; i < n; ++i) j.push_back(a[i]);
  return j;
}

// Non-finite numbers become null in nlohmann's dump: the page sees "no value".
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

void put_u32(std::string& out, uint32_t v) {
  const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                              static_cast<unsigned char>(v >> 16),
                              static_cast<unsigned char>(v >> 24)};
  out.append(reinterpret_cast<const char*>(b), 4);
}

}  // namespace

std::string encode_hello(const HelloInfo& h) {
  json j = {{"type", "hello"},   {"protocol", 1},          {"source", h.source},
            {"read_only", h.read_only}, {"rate_hz", h.rate_hz}, {"vfix_version", version()},
            {"script", h.script}};
  return dump(j);
}

std::string encode_mesh(uint32_t id, uint32_t generation, const float* xyz, uint32_t vertices,
                        const uint32_t* indices, uint32_t triangles) {
  std::string out;
  out.reserve(20 + 12 * static_cast<std::size_t>(vertices) + 12 * static_cast<std::size_t>(triangles));
  out.append("VFXM", 4);
  put_u32(out, id);
  put_u32(out, generation);
  put_u32(out, vertices);
  put_u32(out, triangles);
  // x86 and ARM Linux are little-endian: the arrays go as they are in memory.
  static_assert(std::endian::native == std::endian::little);
  out.append(reinterpret_cast<const char*>(xyz), 12 * static_cast<std::size_t>(vertices));
  out.append(reinterpret_cast<const char*>(indices), 12 * static_cast<std::size_t>(triangles));
  return out;
}

namespace {

bool is_plan(const std::vector<ScanPlanRef>* plans, const std::string& name) {
  if (plans == nullptr) return false;
  return std::any_of(plans->begin(), plans->end(),
                     [&](const ScanPlanRef& p) { return p.curve == name; });
}

// The models part of a scene message, and their binary meshes.
json models_json(const model::ModelLibrary& library, uint64_t generation,
                 std::vector<std::string>* meshes, MeshDecimator* decimator, bool* pending,
                 const std::vector<ScanPlanRef>* plans) {
  json models = json::array();
  uint32_t id = 0;
  for (const model::Model* m : library.models()) {
    json e = {{"id", id}, {"name", m->name()}};
    if (is_plan(plans, m->name())) e["scan_plan"] = true;
    if (m->model_kind() == VFIX_MODEL_SURFACE && m->surface_now() != nullptr &&
        m->surface_now()->mesh) {
      const std::shared_ptr<const geometry::ClosestMesh> mesh = m->surface_now()->mesh;
      const uint32_t limit = decimator != nullptr ? decimator->options().max_triangles
                                                  : kMaxDisplayTriangles;
      e["kind"] = "mesh";
      e["triangles"] = mesh->triangle_count();
      e["binary"] = true;
      std::shared_ptr<const DisplayMesh> shown;
      if (mesh->triangle_count() <= limit) {
        // Under the budget: as it is, and no worker involved.
        shown = std::make_shared<const DisplayMesh>(make_display_mesh(mesh, {limit, 0}));
      } else if (decimator != nullptr) {
        shown = decimator->find(mesh);
      } else {
        shown = std::make_shared<const DisplayMesh>(make_display_mesh(mesh, {limit}));
      }
      e["decimated"] = shown != nullptr && shown->decimated;
      if (!shown) {
        // Decimation under way (or failed): no binary message for it in
        // this scene; the page keeps what it drew and says "decimating".
        e["pending"] = true;
        e["displayed_triangles"] = 0;
        e["binary"] = false;
        if (pending != nullptr) *pending = true;
      } else {
        e["displayed_triangles"] = shown->triangles();
        if (shown->provisional) {
          // A first pass: the proper decimation follows in a scene of the
          // same generation.
          e["refining"] = true;
          if (pending != nullptr) *pending = true;
        }
        if (shown->decimated)
          e["decimation"] = {{"method", shown->method},
                             {"max_error", shown->max_error},
                             {"mean_error", shown->mean_error},
                             {"error_samples", shown->error_samples},
                             {"seconds", shown->seconds},
                             {"limit", limit}};
        if (meshes != nullptr)
          meshes->push_back(encode_mesh(id, static_cast<uint32_t>(generation), shown->xyz.data(),
                                        shown->vertices(), shown->indices.data(),
                                        shown->triangles()));
      }
    } else if (m->model_kind() == VFIX_MODEL_CURVE && m->curve_now() != nullptr) {
      json pts = json::array();
      for (const Vec3& p : m->curve_now()->curve.vertices()) pts.push_back(vec(p));
      e["kind"] = "curve";
      e["points"] = std::move(pts);
    } else {
      e["kind"] = "unknown";
    }
    models.push_back(std::move(e));
    ++id;
  }
  return models;
}

// The scene message's "scan_plan": the shown plan's points (m, W, z = 0 as
// planned), its model, length and the modes that follow it; null when the
// scene has none or its model is not a curve.
json scan_plan_json(const model::ModelLibrary* library, const std::vector<ScanPlanRef>* plans) {
  if (library == nullptr || plans == nullptr) return nullptr;
  const int shown = shown_scan_plan(*plans);
  if (shown < 0) return nullptr;
  const ScanPlanRef& ref = (*plans)[static_cast<std::size_t>(shown)];
  uint32_t id = 0;
  for (const model::Model* m : library->models()) {
    if (m->name() == ref.curve) {
      if (m->model_kind() != VFIX_MODEL_CURVE || m->curve_now() == nullptr) return nullptr;
      const geometry::Curve& c = m->curve_now()->curve;
      json pts = json::array();
      for (const Vec3& p : c.vertices()) pts.push_back(vec(p));
      return {{"name", ref.curve}, {"model", id},       {"points", std::move(pts)},
              {"length", c.length()}, {"modes", ref.modes}};
    }
    ++id;
  }
  return nullptr;
}

}  // namespace

std::vector<ScanPlanRef> scan_plans_of(const SceneSpec& spec) {
  std::vector<ScanPlanRef> plans;
  for (const CurveSpec& c : spec.curves) {
    if (!(c.plan.spacing > 0)) continue;
    ScanPlanRef ref{c.name, {}};
    for (const ModeSpec& m : spec.modes)
      for (const ParamValue& p : m.plugin.params)
        if (p.type == VFIX_PARAM_CURVE && p.text == c.name &&
            std::find(ref.modes.begin(), ref.modes.end(), m.name) == ref.modes.end())
          ref.modes.push_back(m.name);
    plans.push_back(std::move(ref));
  }
  return plans;
}

int shown_scan_plan(const std::vector<ScanPlanRef>& plans) {
  for (std::size_t i = 0; i < plans.size(); ++i)
    if (!plans[i].modes.empty()) return static_cast<int>(i);
  return plans.empty() ? -1 : 0;
}

std::string encode_models_scene(const model::ModelLibrary* library, uint64_t generation,
                                const std::vector<SceneFixture>& fixture_list,
                                const std::vector<std::string>& mode_names, bool has_slave,
                                std::vector<std::string>* meshes, MeshDecimator* decimator,
                                bool* pending, const std::vector<ScanPlanRef>* plans) {
  if (pending != nullptr) *pending = false;
  json fixtures = json::array();
  for (std::size_t k = 0; k < fixture_list.size(); ++k) {
    json f = {{"index", k}, {"name", fixture_list[k].name}};
    if (!fixture_list[k].plugin.empty()) f["plugin"] = fixture_list[k].plugin;
    fixtures.push_back(std::move(f));
  }
  json j = {{"type", "scene"},
            {"generation", generation},
            {"models", library != nullptr
                           ? models_json(*library, generation, meshes, decimator, pending, plans)
                           : json::array()},
            {"scan_plan", scan_plan_json(library, plans)},
            {"fixtures", std::move(fixtures)},
            {"modes", mode_names},
            {"has_slave", has_slave}};
  return dump(j);
}

namespace {

json instances_json(const std::vector<InstanceParams>& instances, bool changes_allowed) {
  json out = json::array();
  for (const InstanceParams& in : instances) {
    // A device's parameters need a restart (restart_reason): shown, not edited.
    const bool device = in.role == "master" || in.role == "slave";
    json params = json::array();
    for (const ShownParam& p : in.params) {
      const ParamValue& v = p.value;
      json value;
      switch (v.type) {
        case VFIX_PARAM_BOOL: value = v.number != 0; break;
        case VFIX_PARAM_VEC3: value = json::array({v.vec[0], v.vec[1], v.vec[2]}); break;
        case VFIX_PARAM_REAL:
        case VFIX_PARAM_INT: value = v.number; break;
        default: value = v.text; break;
      }
      const bool model = v.type == VFIX_PARAM_MODEL || v.type == VFIX_PARAM_CURVE;
      json e = {{"name", v.name},
                {"type", plugin::param_type_name(v.type)},
                {"value", std::move(value)},
                {"unit", p.unit},
                {"text", p.text},
                {"editable", changes_allowed && !device && !model},
                {"doc", p.doc}};
      if (p.ranged) {
        e["min"] = p.min;
        e["max"] = p.max;
        e["range"] = p.range;
      }
      params.push_back(std::move(e));
    }
    json i = {{"name", in.name}, {"role", in.role}, {"plugin", in.plugin}, {"params", std::move(params)}};
    if (device) i["restart"] = true;
    out.push_back(std::move(i));
  }
  return out;
}

}  // namespace

std::string encode_scene(const SceneGeneration& g, uint64_t generation,
                         std::vector<std::string>* meshes, SceneNames* names,
                         MeshDecimator* decimator, bool* pending,
                         const std::vector<InstanceParams>* instances, bool changes_allowed,
                         const std::vector<ScanPlanRef>* plans) {
  if (pending != nullptr) *pending = false;
  json models = models_json(g.models(), generation, meshes, decimator, pending, plans);
  // Fixtures by leaf index, as the telemetry's element_leaf and fixtures[].
  SceneNames n;
  json fixtures = json::array();
  const render::Composition& comp = g.scene().composition();
  for (uint32_t k = 0; k < comp.leaf_count(); ++k) {
    const std::string& label = comp.leaf_label(k);
    n.fixtures.push_back(label);
    json f = {{"index", k}, {"name", label}};
    for (const BuiltPlugin& p : g.plugins())
      if (p.role == "fixture" && p.instance == label) f["plugin"] = p.plugin;
    fixtures.push_back(std::move(f));
  }
  json modes = json::array();
  if (const ModeSet* ms = g.modes())
    for (uint32_t i = 0; i < ms->size(); ++i) {
      n.modes.push_back(ms->name(i));
      modes.push_back(ms->name(i));
    }
  if (names != nullptr) *names = std::move(n);
  bool has_slave = false;
  for (const BuiltPlugin& p : g.plugins()) has_slave = has_slave || p.role == "slave";
  json j = {{"type", "scene"},        {"generation", generation}, {"models", std::move(models)},
            {"scan_plan", scan_plan_json(&g.models(), plans)},
            {"fixtures", std::move(fixtures)},
            {"modes", std::move(modes)}, {"has_slave", has_slave}};
  if (instances != nullptr) j["instances"] = instances_json(*instances, changes_allowed);
  return dump(j);
}

void put_scan(json& frame, const FrameStats& stats) {
  if (!std::isfinite(stats.scan_s)) return;
  frame["scan"] = {{"s", stats.scan_s},
                   {"length", stats.scan_length},
                   {"progress", stats.scan_length > 0
                                    ? std::clamp(stats.scan_s / stats.scan_length, 0.0, 1.0)
                                    : 0.0},
                   {"segment", stats.scan_segment}};
}

bool scan_progress(const model::Model& plan, const Vec3& slave_p_W, vfix_query_cache* cache,
                   FrameStats* stats) {
  vfix_curve_point cp{};
  cp.struct_size = sizeof cp;
  const double q[3] = {slave_p_W.x(), slave_p_W.y(), slave_p_W.z()};
  if (plan.closest_curve(q, cache, &cp) != 0) return false;
  stats->scan_s = cp.s;
  stats->scan_length = cp.length;
  stats->scan_segment = cp.segment;
  return true;
}

std::string encode_frame(const TelemetrySample& s, const FrameStats& stats,
                         const SceneNames& names) {
  auto element = [](const vfix_vf_element& e) {
    return json{{"p", arr(e.p_WC, 3)},     {"R", arr(e.R_WC, 9)},     {"k_pos", arr(e.k_pos, 3)},
                {"k_neg", arr(e.k_neg, 3)}, {"b_pos", arr(e.b_pos, 3)}, {"b_neg", arr(e.b_neg, 3)},
                {"a_pos", arr(e.a_pos, 3)}, {"a_neg", arr(e.a_neg, 3)}};
  };
  json fixtures = json::array();
  json others = json::array();
  const std::size_t nf = std::max<std::size_t>(names.fixtures.size(), s.fixture_count);
  std::vector<json> per(nf, json::array());
  std::vector<Vec3> f(nf, Vec3::Zero());
  for (uint32_t i = 0; i < s.element_count; ++i) {
    const uint16_t leaf = s.element_leaf[i];
    if (leaf < nf) {
      per[leaf].push_back(element(s.elements[i]));
      f[leaf] += render::element_force(s.elements[i], s.master_p_W, s.master_v_W);
    } else {
      others.push_back(element(s.elements[i]));
    }
  }
  for (std::size_t k = 0; k < nf; ++k) {
    const bool attributed = k < s.fixture_count;
    const bool active = attributed ? s.fixtures[k].active : !per[k].empty();
    json fx = {{"index", k},
               {"active", active},
               {"f", vec(attributed ? s.fixtures[k].f_W : f[k])},
               {"elements", std::move(per[k])}};
    if (attributed) fx["chosen"] = s.fixtures[k].chosen;
    else fx["chosen"] = active;
    fixtures.push_back(std::move(fx));
  }
  json master = {{"p", vec(s.master_p_W)}, {"R", arr(s.master_R_WT, 9)}, {"v", vec(s.master_v_W)},
                 {"f", vec(s.master_f_W)}, {"silent", s.master_silent}};
  json slave = nullptr;
  if (s.has_slave)
    slave = {{"p", vec(s.slave_p_W)}, {"R", arr(s.slave_R_WT, 9)}, {"f", vec(s.slave_f_W)},
             {"silent", s.slave_silent}};
  const std::string mode = s.mode < names.modes.size() ? names.modes[s.mode] : std::string();
  json j = {{"type", "frame"},
            {"t", s.t},
            {"tick", s.tick},
            {"mode", mode.empty() ? json(nullptr) : json(mode)},
            {"ramping", s.ramping},
            {"master", std::move(master)},
            {"slave", std::move(slave)},
            {"fixtures", std::move(fixtures)},
            {"other_elements", std::move(others)},
            {"elements_total", s.element_total},
            {"distance", {{"surface", std::isfinite(stats.surface) ? json(stats.surface) : json(nullptr)},
                          {"path", std::isfinite(stats.path) ? json(stats.path) : json(nullptr)}}},
            {"stats", {{"f_max", stats.f_max}, {"f_min", stats.f_min}, {"samples", stats.samples}}}};
  put_scan(j, stats);
  return dump(j);
}

std::string encode_event(double t, const std::string& kind, const std::string& text) {
  return dump(json{{"type", "event"}, {"t", t}, {"kind", kind}, {"text", text}});
}

}  // namespace vfix::view
