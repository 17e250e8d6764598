// Composition of fixtures: the tree the DSL builds and the scene evaluates
// each tick. Leaves are element sources (fixture instances); inner nodes
//   sum       every child's elements (the renderer adds their forces)
//   gate      the child's elements only while the tool is within `distance`
//             of the nearest of their frame origins, released beyond
//             distance + hysteresis so the boundary does not chatter
//   priority  the elements of the first child that returns any
//   scale     the child's elements with k, b and a times `factor` (a fade;
//             deadbands and frames unchanged), so the force scales exactly
// Nodes write straight into the caller's buffer (a gate or a priority
// discards what a child wrote by returning fewer elements), so evaluation
// needs no scratch memory. Optionally each element is stamped with the leaf
// that wrote it (its index among the leaves, in the order they were made),
// in a second array aligned with the elements: the stamps are written and
// dropped with the elements, so they stay aligned through gates, priorities
// and scales. A recorder uses them to attribute force to fixtures.
//
// An observed evaluation (the scene's one per tick) also records what each
// leaf returned and which child each priority chose, and counts the choices
// per child (preallocated when the node is made): what a report needs to say
// that a priority's first child starved the others. Other evaluations (the
// fading mode's in a ramp, a check's probe) leave the record alone.
//
// Threads: building is [main-thread] (allocates); evaluate() is
// [haptic-thread]: no allocation, lock or exception, one pass over the tree.
// set_factor() and set_distance() are [thread-safe] (atomics): a mode switch
// may fade or re-gate while the loop runs.
#pragma once

#include <vfix/abi.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace vfix::render {

// Something that writes elements: a fixture instance, a test's lambda.
struct ElementSource {
  void* self = nullptr;
  // [haptic-thread] At most `capacity` elements into `out`; how many.
  uint32_t (*evaluate)(void* self, const vfix_fixture_input& in, vfix_vf_element* out,
                       uint32_t capacity) noexcept = nullptr;
};

// [any] Every gain and bias of `e` is zero (k, b and a, both sides of
// every axis): it renders no force wherever the tool is. A fixture that
// does not apply returns no element; an inert one still wins a priority.
bool element_inert(const vfix_vf_element& e) noexcept;

class Composition {
 public:
  using NodeId = uint32_t;

  // [main-thread] Each returns the new node's id; children must exist.
  // Throws std::invalid_argument for a bad child, factor or distance.
  NodeId leaf(ElementSource source, std::string label = {});
  NodeId sum(std::vector<NodeId> children);
  NodeId gate(NodeId child, double distance_m, double hysteresis_m);
  NodeId priority(std::vector<NodeId> children);
  NodeId scale(NodeId child, double factor);
  // [main-thread] Which node evaluate() starts from (default: the last made).
  void set_root(NodeId root);

  // [thread-safe] Runtime changes; false for a node of another kind or a
  // value out of range (factor in [0, 10], distance > 0 and finite).
  bool set_factor(NodeId scale_node, double factor) noexcept;
  bool set_distance(NodeId gate_node, double distance_m) noexcept;

  // [haptic-thread] Elements of the whole tree into `out`; how many.
  // Zero for an empty composition. `leaf_of`, when given (at least as long
  // as `out`; a shorter one is ignored, nothing stamped), receives for each
  // returned element i the index of the leaf that produced it (leaf_label()).
  uint32_t evaluate(const vfix_fixture_input& in, std::span<vfix_vf_element> out,
                    std::span<uint16_t> leaf_of = {}) noexcept;
  // [haptic-thread] The same from another node (each behaviour mode renders
  // a subtree of its own). `root` must be an id this composition returned:
  // any other is the engine's bug, a failed VFIX_DEMAND (core/check.hpp;
  // zero elements, and on the haptic thread the loop stops).
  uint32_t evaluate_from(NodeId root, const vfix_fixture_input& in,
                         std::span<vfix_vf_element> out,
                         std::span<uint16_t> leaf_of = {}) noexcept;
  // [haptic-thread] The same, observed: first clears the last tick's record
  // (every leaf returned nothing, no priority chose), then records this
  // evaluation's and adds its priority choices to the counters. Zero for an
  // empty composition (any root).
  uint32_t evaluate_observed(NodeId root, const vfix_fixture_input& in,
                             std::span<vfix_vf_element> out,
                             std::span<uint16_t> leaf_of = {}) noexcept;
  // [haptic-thread] A tick that evaluates nothing (a mode without fixtures):
  // the record says so. Counters are unchanged.
  void clear_observation() noexcept;
  NodeId root() const noexcept { return root_; }

  // Of the last observed evaluation [haptic-thread, or main once the loop
  // has joined]: how many elements leaf `leaf_index` returned (0: not
  // evaluated, or returned none), before a gate or priority above dropped
  // them.
  uint32_t leaf_returned(uint32_t leaf_index) const noexcept;
  static constexpr uint32_t kNoChoice = ~0u;
  // The priorities, in the order they were made.
  uint32_t priority_count() const noexcept { return static_cast<uint32_t>(priorities_.size()); }
  NodeId priority_node(uint32_t i) const noexcept;
  // Which child (its index among the node's children) the last observed
  // evaluation chose; kNoChoice when none gave elements, the node was not
  // evaluated, or `node` is no priority.
  uint32_t priority_choice(NodeId node) const noexcept;
  // [main, after the loop] Over all observed evaluations of priority `node`:
  // how often it was evaluated, how often each child was chosen, and how
  // often the chosen child's elements were all inert (every k, b and a zero:
  // no force at all, and still the children after it were not asked).
  // Empty spans / 0 for a node that is no priority.
  uint64_t priority_evaluations(NodeId node) const noexcept;
  std::span<const uint64_t> priority_chosen(NodeId node) const noexcept;
  std::span<const uint64_t> priority_chosen_inert(NodeId node) const noexcept;
  // [any thread, while the loop evaluates] The same counts so far, each
  // read on its own (relaxed: a chosen count read after the evaluations
  // may be a tick ahead of them): the live view's starvation warning.
  uint64_t priority_evaluations_now(NodeId node) const noexcept;
  uint64_t priority_chosen_now(NodeId node, uint32_t child, bool inert = false) const noexcept;

  // [main] A node's children (empty for a leaf) and a short text for it
  // made of its leaves' labels: "priority(on_path, on_surface)",
  // "(a + gate(b))", "scale(c)" (a one-child sum is its child's text).
  std::span<const NodeId> children(NodeId node) const noexcept;
  std::string describe(NodeId node) const;
  bool is_leaf(NodeId node) const noexcept;
  // kLeaf nodes: their index among the leaves (leaf_label); else ~0u.
  uint32_t leaf_index_of(NodeId node) const noexcept;

  std::size_t node_count() const noexcept { return nodes_.size(); }
  bool empty() const noexcept { return nodes_.empty(); }
  // [main-thread] Whether the gate is engaged now (tests, reports).
  bool gate_engaged(NodeId gate_node) const noexcept;

  // [any, after building] The leaves, in the order leaf() made them: the
  // stamps evaluate() writes index this list. leaf_label(i) is the label
  // leaf() was given ("" for i >= leaf_count()); leaf_node(i) its node id.
  uint32_t leaf_count() const noexcept { return static_cast<uint32_t>(leaves_.size()); }
  const std::string& leaf_label(uint32_t leaf_index) const noexcept;
  NodeId leaf_node(uint32_t leaf_index) const noexcept;
  // At most this many leaves (the stamps are 16 bits); leaf() throws beyond.
  static constexpr uint32_t kMaxLeaves = 0xffff;

 private:
  enum class Op : uint8_t { kLeaf, kSum, kGate, kPriority, kScale };
  struct Node {
    Op op = Op::kLeaf;
    ElementSource source;
    std::string label;
    std::vector<NodeId> children;
    std::atomic<double> value{0};  // gate distance or scale factor
    double hysteresis = 0;
    bool engaged = false;          // gate state, haptic thread only
    int depth = 1;                 // levels of the tree below and at this node
    uint16_t leaf_index = 0;       // kLeaf: its place in leaves_
    // Observation (evaluate_observed), haptic thread only.
    uint32_t returned = 0;         // kLeaf: elements returned this tick
    uint32_t choice = kNoChoice;   // kPriority: the child chosen this tick
    uint64_t evaluations = 0;      // kPriority: observed evaluations
    std::vector<uint64_t> chosen;        // kPriority: per child, sized when made
    std::vector<uint64_t> chosen_inert;  // kPriority: per child, sized when made
  };
  // The observation counters have one writer (the evaluating thread):
  // a relaxed load and store, the instructions of `++`, so that the *_now
  // readers may read them while it runs.
  static void bump(uint64_t& c) noexcept {
    std::atomic_ref<uint64_t> a(c);
    a.store(a.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  static uint64_t read(const uint64_t& c) noexcept {
    return std::atomic_ref<uint64_t>(const_cast<uint64_t&>(c)).load(std::memory_order_relaxed);
  }
  NodeId add(std::unique_ptr<Node> node);
  void check_child(NodeId child) const;
  // `stamps`: null, or aligned with `out` (capacity entries).
  uint32_t eval(NodeId id, const vfix_fixture_input& in, vfix_vf_element* out, uint16_t* stamps,
                uint32_t capacity, int depth, bool observe) noexcept;
  uint32_t evaluate_impl(NodeId root, const vfix_fixture_input& in,
                         std::span<vfix_vf_element> out, std::span<uint16_t> leaf_of,
                         bool observe) noexcept;

  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<NodeId> leaves_;
  std::vector<NodeId> priorities_;
  NodeId root_ = 0;
};

}  // namespace vfix::render
