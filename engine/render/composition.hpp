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
// needs no scratch memory.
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
  // Zero for an empty composition.
  uint32_t evaluate(const vfix_fixture_input& in, std::span<vfix_vf_element> out) noexcept;
  // [haptic-thread] The same from another node (each behaviour mode renders
  // a subtree of its own). `root` must be an id this composition returned:
  // any other is the engine's bug, a failed VFIX_DEMAND (core/check.hpp;
  // zero elements, and on the haptic thread the loop stops).
  uint32_t evaluate_from(NodeId root, const vfix_fixture_input& in,
                         std::span<vfix_vf_element> out) noexcept;
  NodeId root() const noexcept { return root_; }

  std::size_t node_count() const noexcept { return nodes_.size(); }
  bool empty() const noexcept { return nodes_.empty(); }
  // [main-thread] Whether the gate is engaged now (tests, reports).
  bool gate_engaged(NodeId gate_node) const noexcept;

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
  };
  NodeId add(std::unique_ptr<Node> node);
  void check_child(NodeId child) const;
  uint32_t eval(NodeId id, const vfix_fixture_input& in, vfix_vf_element* out,
                uint32_t capacity, int depth) noexcept;

  std::vector<std::unique_ptr<Node>> nodes_;
  NodeId root_ = 0;
};

}  // namespace vfix::render
