#include "register/kd_tree.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace vfix::reg {

KdTree::KdTree(const Points& points, int leaf_size) {
  if (points.rows() == 0) throw std::invalid_argument("KdTree: no points");
  if (points.rows() > std::numeric_limits<int32_t>::max() / 4)
    throw std::invalid_argument("KdTree: too many points");
  const auto n = static_cast<int32_t>(points.rows());
  order_.resize(static_cast<size_t>(n));
  std::iota(order_.begin(), order_.end(), 0);
  xyz_.resize(3 * static_cast<size_t>(n));
  for (int32_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) xyz_[3 * static_cast<size_t>(i) + static_cast<size_t>(d)] = points(i, d);
  nodes_.reserve(static_cast<size_t>(2 * n / std::max(1, leaf_size) + 2));
  build(0, n, std::max(1, leaf_size));
  // Points in tree order, so a leaf reads contiguous memory.
  std::vector<double> sorted(xyz_.size());
  for (size_t i = 0; i < order_.size(); ++i)
    for (size_t d = 0; d < 3; ++d) sorted[3 * i + d] = xyz_[3 * static_cast<size_t>(order_[i]) + d];
  xyz_.swap(sorted);
}

int32_t KdTree::build(int32_t begin, int32_t end, int leaf_size) {
  Node node{};
  for (int d = 0; d < 3; ++d) {
    node.lo[d] = std::numeric_limits<double>::infinity();
    node.hi[d] = -std::numeric_limits<double>::infinity();
  }
  for (int32_t i = begin; i < end; ++i) {
    const double* p = &xyz_[3 * static_cast<size_t>(order_[static_cast<size_t>(i)])];
    for (int d = 0; d < 3; ++d) {
      node.lo[d] = std::min(node.lo[d], p[d]);
      node.hi[d] = std::max(node.hi[d], p[d]);
    }
  }
  node.begin = begin;
  node.end = end;
  node.left = node.right = -1;
  const auto id = static_cast<int32_t>(nodes_.size());
  nodes_.push_back(node);
  if (end - begin <= leaf_size) return id;
  int axis = 0;
  for (int d = 1; d < 3; ++d)
    if (node.hi[d] - node.lo[d] > node.hi[axis] - node.lo[axis]) axis = d;
  const int32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int32_t a, int32_t b) {
                     return xyz_[3 * static_cast<size_t>(a) + static_cast<size_t>(axis)] <
                            xyz_[3 * static_cast<size_t>(b) + static_cast<size_t>(axis)];
                   });
  const int32_t left = build(begin, mid, leaf_size);
  const int32_t right = build(mid, end, leaf_size);
  nodes_[static_cast<size_t>(id)].left = left;
  nodes_[static_cast<size_t>(id)].right = right;
  return id;
}

double KdTree::box_d2(const Node& n, const Vec3& q) noexcept {
  double d2 = 0;
  for (int d = 0; d < 3; ++d) {
    const double e = std::max({n.lo[d] - q[d], 0.0, q[d] - n.hi[d]});
    d2 += e * e;
  }
  return d2;
}

void KdTree::radius(const Vec3& q, double r2, std::vector<Neighbour>& out, bool tree_positions) const {
  int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<size_t>(stack[--top])];
    if (box_d2(n, q) > r2) continue;
    if (n.left < 0) {
      for (int32_t i = n.begin; i < n.end; ++i) {
        const double* p = &xyz_[3 * static_cast<size_t>(i)];
        const double dx = p[0] - q.x(), dy = p[1] - q.y(), dz = p[2] - q.z();
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 <= r2) out.push_back({tree_positions ? i : order_[static_cast<size_t>(i)], d2});
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
}

void KdTree::leaves(const Vec3& q, double r2, std::vector<std::pair<int32_t, int32_t>>& out) const {
  int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<size_t>(stack[--top])];
    if (box_d2(n, q) > r2) continue;
    if (n.left < 0) {
      // Adjacent leaves come out adjacent (right pushed first, left popped
      // first): merge them into one range.
      if (!out.empty() && out.back().second == n.begin) {
        out.back().second = n.end;
      } else {
        out.emplace_back(n.begin, n.end);
      }
    } else {
      stack[top++] = n.right;
      stack[top++] = n.left;
    }
  }
}

Neighbour KdTree::nearest(const Vec3& q) const {
  Neighbour best{-1, std::numeric_limits<double>::infinity()};
  int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<size_t>(stack[--top])];
    if (box_d2(n, q) >= best.d2) continue;
    if (n.left < 0) {
      for (int32_t i = n.begin; i < n.end; ++i) {
        const double* p = &xyz_[3 * static_cast<size_t>(i)];
        const double dx = p[0] - q.x(), dy = p[1] - q.y(), dz = p[2] - q.z();
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 < best.d2) best = {order_[static_cast<size_t>(i)], d2};
      }
    } else {
      // Nearer child last, so it is popped first and tightens the bound.
      const Node& l = nodes_[static_cast<size_t>(n.left)];
      const Node& r = nodes_[static_cast<size_t>(n.right)];
      const bool left_first = box_d2(l, q) <= box_d2(r, q);
      stack[top++] = left_first ? n.right : n.left;
      stack[top++] = left_first ? n.left : n.right;
    }
  }
  return best;
}

}  // namespace vfix::reg
