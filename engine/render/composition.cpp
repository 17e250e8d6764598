#include "render/composition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.hpp"

namespace vfix::render {

namespace {

// Children are made before parents, so a tree is at most as deep as it has
// nodes; add() refuses deeper trees (a script can chain named fixtures
// without nesting), so evaluate() recursing past this is a corrupted id.
constexpr int kMaxDepth = 64;

bool distance_ok(double d) { return std::isfinite(d) && d > 0; }
bool factor_ok(double f) { return std::isfinite(f) && f >= 0 && f <= 10; }

}  // namespace

bool element_inert(const vfix_vf_element& e) noexcept {
  for (int a = 0; a < 3; ++a)
    if (e.k_pos[a] != 0 || e.k_neg[a] != 0 || e.b_pos[a] != 0 || e.b_neg[a] != 0 ||
        e.a_pos[a] != 0 || e.a_neg[a] != 0)
      return false;
  return true;
}

Composition::NodeId Composition::add(std::unique_ptr<Node> node) {
  for (NodeId c : node->children) node->depth = std::max(node->depth, nodes_[c]->depth + 1);
  VFIX_THROW_UNLESS(node->depth <= kMaxDepth, "composition: node ", nodes_.size(),
                    " would make the tree ", node->depth, " levels deep; at most ", kMaxDepth,
                    " are allowed");
  nodes_.push_back(std::move(node));
  root_ = static_cast<NodeId>(nodes_.size() - 1);
  return root_;
}

void Composition::check_child(NodeId child) const {
  if (child >= nodes_.size())
    throw std::invalid_argument("composition: child node " + std::to_string(child) +
                                " does not exist");
}

Composition::NodeId Composition::leaf(ElementSource source, std::string label) {
  if (source.evaluate == nullptr) throw std::invalid_argument("composition: a leaf needs a source");
  if (leaves_.size() >= kMaxLeaves)
    throw std::invalid_argument("composition: more than " + std::to_string(kMaxLeaves) + " leaves");
  auto n = std::make_unique<Node>();
  n->op = Op::kLeaf;
  n->source = source;
  n->label = std::move(label);
  n->leaf_index = static_cast<uint16_t>(leaves_.size());
  leaves_.reserve(leaves_.size() + 1);  // add() then cannot fail after the push
  const NodeId id = add(std::move(n));
  leaves_.push_back(id);
  return id;
}

Composition::NodeId Composition::sum(std::vector<NodeId> children) {
  for (NodeId c : children) check_child(c);
  auto n = std::make_unique<Node>();
  n->op = Op::kSum;
  n->children = std::move(children);
  return add(std::move(n));
}

Composition::NodeId Composition::priority(std::vector<NodeId> children) {
  for (NodeId c : children) check_child(c);
  auto n = std::make_unique<Node>();
  n->op = Op::kPriority;
  n->children = std::move(children);
  n->chosen.assign(n->children.size(), 0);
  n->chosen_inert.assign(n->children.size(), 0);
  priorities_.reserve(priorities_.size() + 1);  // add() then cannot fail after the push
  const NodeId id = add(std::move(n));
  priorities_.push_back(id);
  return id;
}

Composition::NodeId Composition::gate(NodeId child, double distance_m, double hysteresis_m) {
  check_child(child);
  if (!distance_ok(distance_m))
    throw std::invalid_argument("composition: gate distance must be a positive length in m");
  if (!std::isfinite(hysteresis_m) || hysteresis_m < 0)
    throw std::invalid_argument("composition: gate hysteresis must be >= 0 m");
  auto n = std::make_unique<Node>();
  n->op = Op::kGate;
  n->children = {child};
  n->value.store(distance_m);
  n->hysteresis = hysteresis_m;
  return add(std::move(n));
}

Composition::NodeId Composition::scale(NodeId child, double factor) {
  check_child(child);
  if (!factor_ok(factor)) throw std::invalid_argument("composition: scale factor must be in [0, 10]");
  auto n = std::make_unique<Node>();
  n->op = Op::kScale;
  n->children = {child};
  n->value.store(factor);
  return add(std::move(n));
}

void Composition::set_root(NodeId root) {
  check_child(root);
  root_ = root;
}

bool Composition::set_factor(NodeId id, double factor) noexcept {
  if (id >= nodes_.size() || nodes_[id]->op != Op::kScale || !factor_ok(factor)) return false;
  nodes_[id]->value.store(factor, std::memory_order_relaxed);
  return true;
}

bool Composition::set_distance(NodeId id, double distance_m) noexcept {
  if (id >= nodes_.size() || nodes_[id]->op != Op::kGate || !distance_ok(distance_m)) return false;
  nodes_[id]->value.store(distance_m, std::memory_order_relaxed);
  return true;
}

bool Composition::gate_engaged(NodeId id) const noexcept {
  return id < nodes_.size() && nodes_[id]->op == Op::kGate && nodes_[id]->engaged;
}

const std::string& Composition::leaf_label(uint32_t leaf_index) const noexcept {
  static const std::string kNone;
  return leaf_index < leaves_.size() ? nodes_[leaves_[leaf_index]]->label : kNone;
}

Composition::NodeId Composition::leaf_node(uint32_t leaf_index) const noexcept {
  return leaf_index < leaves_.size() ? leaves_[leaf_index] : ~NodeId{0};
}

uint32_t Composition::leaf_returned(uint32_t leaf_index) const noexcept {
  return leaf_index < leaves_.size() ? nodes_[leaves_[leaf_index]]->returned : 0;
}

Composition::NodeId Composition::priority_node(uint32_t i) const noexcept {
  return i < priorities_.size() ? priorities_[i] : ~NodeId{0};
}

uint32_t Composition::priority_choice(NodeId id) const noexcept {
  return id < nodes_.size() && nodes_[id]->op == Op::kPriority ? nodes_[id]->choice : kNoChoice;
}

uint64_t Composition::priority_evaluations(NodeId id) const noexcept {
  return id < nodes_.size() && nodes_[id]->op == Op::kPriority ? nodes_[id]->evaluations : 0;
}

std::span<const uint64_t> Composition::priority_chosen(NodeId id) const noexcept {
  if (id >= nodes_.size() || nodes_[id]->op != Op::kPriority) return {};
  return nodes_[id]->chosen;
}

std::span<const uint64_t> Composition::priority_chosen_inert(NodeId id) const noexcept {
  if (id >= nodes_.size() || nodes_[id]->op != Op::kPriority) return {};
  return nodes_[id]->chosen_inert;
}

uint64_t Composition::priority_evaluations_now(NodeId id) const noexcept {
  if (id >= nodes_.size() || nodes_[id]->op != Op::kPriority) return 0;
  return read(nodes_[id]->evaluations);
}

uint64_t Composition::priority_chosen_now(NodeId id, uint32_t child, bool inert) const noexcept {
  if (id >= nodes_.size() || nodes_[id]->op != Op::kPriority) return 0;
  const std::vector<uint64_t>& v = inert ? nodes_[id]->chosen_inert : nodes_[id]->chosen;
  return child < v.size() ? read(v[child]) : 0;
}

std::span<const Composition::NodeId> Composition::children(NodeId id) const noexcept {
  if (id >= nodes_.size()) return {};
  return nodes_[id]->children;
}

bool Composition::is_leaf(NodeId id) const noexcept {
  return id < nodes_.size() && nodes_[id]->op == Op::kLeaf;
}

uint32_t Composition::leaf_index_of(NodeId id) const noexcept {
  return is_leaf(id) ? nodes_[id]->leaf_index : ~0u;
}

std::string Composition::describe(NodeId id) const {
  if (id >= nodes_.size()) return "?";
  const Node& n = *nodes_[id];
  if (n.op == Op::kLeaf) {
    if (!n.label.empty()) return n.label;
    std::string s("leaf ");
    s.append(std::to_string(n.leaf_index));
    return s;
  }
  if (n.op == Op::kSum && n.children.size() == 1) return describe(n.children[0]);
  // Appended piece by piece: GCC 12's -Wrestrict misfires on "(" + string.
  std::string s;
  const char* sep = ", ";
  switch (n.op) {
    case Op::kSum: s.append("("); sep = " + "; break;
    case Op::kPriority: s.append("priority("); break;
    case Op::kGate: s.append("gate("); break;
    case Op::kScale: s.append("scale("); break;
    case Op::kLeaf: break;
  }
  for (std::size_t i = 0; i < n.children.size(); ++i) {
    if (i > 0) s.append(sep);
    s.append(describe(n.children[i]));
  }
  s.append(")");
  return s;
}

uint32_t Composition::evaluate(const vfix_fixture_input& in, std::span<vfix_vf_element> out,
                               std::span<uint16_t> leaf_of) noexcept {
  if (nodes_.empty()) return 0;
  return evaluate_from(root_, in, out, leaf_of);
}

uint32_t Composition::evaluate_from(NodeId root, const vfix_fixture_input& in,
                                    std::span<vfix_vf_element> out,
                                    std::span<uint16_t> leaf_of) noexcept {
  return evaluate_impl(root, in, out, leaf_of, false);
}

uint32_t Composition::evaluate_observed(NodeId root, const vfix_fixture_input& in,
                                        std::span<vfix_vf_element> out,
                                        std::span<uint16_t> leaf_of) noexcept {
  clear_observation();
  if (nodes_.empty()) return 0;
  return evaluate_impl(root, in, out, leaf_of, true);
}

void Composition::clear_observation() noexcept {
  for (NodeId l : leaves_) nodes_[l]->returned = 0;
  for (NodeId p : priorities_) nodes_[p]->choice = kNoChoice;
}

uint32_t Composition::evaluate_impl(NodeId root, const vfix_fixture_input& in,
                                    std::span<vfix_vf_element> out, std::span<uint16_t> leaf_of,
                                    bool observe) noexcept {
  if (out.empty()) return 0;
  const uint32_t cap = out.size() > UINT32_MAX ? UINT32_MAX : static_cast<uint32_t>(out.size());
  uint16_t* stamps = leaf_of.size() >= out.size() ? leaf_of.data() : nullptr;
  return eval(root, in, out.data(), stamps, cap, 0, observe);
}

uint32_t Composition::eval(NodeId id, const vfix_fixture_input& in, vfix_vf_element* out,
                           uint16_t* stamps, uint32_t capacity, int depth, bool observe) noexcept {
  // Ids come from this composition's own builders (children before
  // parents): one out of range, or a walk deeper than any tree built so,
  // is the engine's bug. Rendering nothing for it would silently drop a
  // fixture; the check stops the loop and says where instead.
  if (!VFIX_DEMAND(id < nodes_.size(), "composition node ", id, " of ", nodes_.size()) ||
      !VFIX_DEMAND(depth <= kMaxDepth, "composition deeper than ", kMaxDepth, " at node ", id))
    return 0;
  if (capacity == 0) return 0;
  Node& n = *nodes_[id];
  switch (n.op) {
    case Op::kLeaf: {
      uint32_t k = n.source.evaluate(n.source.self, in, out, capacity);
      if (k > capacity) k = capacity;
      if (stamps != nullptr) std::fill_n(stamps, k, n.leaf_index);
      if (observe) n.returned = k;
      return k;
    }
    case Op::kSum: {
      uint32_t used = 0;
      for (NodeId c : n.children)
        used += eval(c, in, out + used, stamps != nullptr ? stamps + used : nullptr,
                     capacity - used, depth + 1, observe);
      return used;
    }
    case Op::kPriority: {
      if (observe) bump(n.evaluations);
      for (uint32_t c = 0; c < n.children.size(); ++c) {
        const uint32_t k = eval(n.children[c], in, out, stamps, capacity, depth + 1, observe);
        if (k == 0) continue;
        if (observe) {
          n.choice = c;
          bump(n.chosen[c]);
          bool inert = true;
          for (uint32_t i = 0; i < k && inert; ++i) inert = element_inert(out[i]);
          if (inert) bump(n.chosen_inert[c]);
        }
        return k;
      }
      return 0;
    }
    case Op::kGate: {
      const uint32_t k = eval(n.children[0], in, out, stamps, capacity, depth + 1, observe);
      // The nearest frame origin: a surface fixture's is the surface point,
      // so this is the tool's distance to what the child renders.
      double nearest = std::numeric_limits<double>::infinity();
      for (uint32_t i = 0; i < k; ++i) {
        const double dx = in.p_WT[0] - out[i].p_WC[0];
        const double dy = in.p_WT[1] - out[i].p_WC[1];
        const double dz = in.p_WT[2] - out[i].p_WC[2];
        const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (d < nearest) nearest = d;  // NaN never is
      }
      const double enter = n.value.load(std::memory_order_relaxed);
      const double leave = enter + n.hysteresis;
      n.engaged = n.engaged ? nearest <= leave : nearest <= enter;
      return n.engaged ? k : 0;
    }
    case Op::kScale: {
      const uint32_t k = eval(n.children[0], in, out, stamps, capacity, depth + 1, observe);
      const double f = n.value.load(std::memory_order_relaxed);
      for (uint32_t i = 0; i < k; ++i) {
        vfix_vf_element& e = out[i];
        for (int a = 0; a < 3; ++a) {
          e.k_pos[a] *= f;
          e.k_neg[a] *= f;
          e.b_pos[a] *= f;
          e.b_neg[a] *= f;
          e.a_pos[a] *= f;
          e.a_neg[a] *= f;
        }
      }
      return k;
    }
  }
  return 0;
}

}  // namespace vfix::render
