#include "geometry/obb_tree.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace vfix::geometry {

namespace {

constexpr uint32_t kStackSize = 128;  // > depth + 1 of any tree we build (median splits: log2(n))
constexpr uint32_t kRoot = UINT32_MAX;
constexpr uint32_t kNone = UINT32_MAX;

}  // namespace

ObbTree::ObbTree(std::shared_ptr<const ClosestMesh> mesh) : mesh_(std::move(mesh)) {
  const auto n = static_cast<uint32_t>(mesh_->triangle_count());
  if (n == 0) return;
  std::vector<Vec3> centroids(n);
  std::vector<uint32_t> perm(n);
  for (uint32_t t = 0; t < n; ++t) {
    const auto& c = mesh_->corners(t);
    centroids[t] = (c.v[0] + c.v[1] + c.v[2]) / 3;
    perm[t] = t;
  }
  pairs_.reserve(n / kLeafSize + 1);
  slots_.reserve(n);
  leaf_ids_.reserve(n);
  slot_leaf_.reserve(n);
  slot_of_.assign(n, 0);
  depth_ = build(kRoot, 0, 0, n, perm, centroids, 1);
  const MeshTopology& topo = mesh_->topology();
  for (Slot& s : slots_) {
    const uint32_t t = leaf_ids_[static_cast<size_t>(&s - slots_.data())];
    for (int i = 0; i < 3; ++i) {
      const uint32_t nb = topo.neighbors[t][i];
      s.nb[i] = nb == kNoNeighbor ? kNone : slot_of_[nb];
    }
  }
  // Median splits: depth = ceil(log2(n / kLeafSize)) + 1 <= 32 for 32-bit
  // counts. A query's stack holds at most depth + 1 entries.
  if (n >= (1u << kCountShift)) throw std::length_error("ObbTree: more than 2^29 triangles");
  if (depth_ + 1 > kStackSize) throw std::length_error("ObbTree: deeper than the query stack");
}

ObbTree::Box ObbTree::fit(const uint32_t* tris, uint32_t count) const {
  // Principal axes of the vertices: for a patch of surface the least axis
  // is its normal, which is what makes the box thin where it matters.
  Vec3 mean = Vec3::Zero();
  for (uint32_t i = 0; i < count; ++i) {
    for (const Vec3& v : mesh_->corners(tris[i]).v) mean += v;
  }
  mean /= 3.0 * count;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (uint32_t i = 0; i < count; ++i) {
    for (const Vec3& v : mesh_->corners(tris[i]).v) cov += (v - mean) * (v - mean).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  // Any orthonormal frame bounds correctly (extents are measured in it);
  // re-orthonormalise so that rounding in the solver cannot skew it.
  Vec3 a0 = eig.eigenvectors().col(0).normalized();
  Vec3 a1 = eig.eigenvectors().col(1);
  a1 = (a1 - a1.dot(a0) * a0).normalized();
  if (!a0.allFinite() || !a1.allFinite()) {
    a0 = Vec3::UnitX();
    a1 = Vec3::UnitY();
  }
  auto measure = [&](const Vec3& x, const Vec3& y, const Vec3& z) {
    Box b{{x, y, z}, {0, 0, 0}, {0, 0, 0}};
    for (int k = 0; k < 3; ++k) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (uint32_t i = 0; i < count; ++i) {
        for (const Vec3& v : mesh_->corners(tris[i]).v) {
          // The same expression the query evaluates (x . a_k), so the box
          // holds every vertex as the query computes it, up to rounding.
          const double s = v.dot(b.axis[k]);
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
      }
      b.c[k] = 0.5 * (lo + hi);
      b.h[k] = 0.5 * (hi - lo);
    }
    return b;
  };
  // Round the axes to what a NodePair stores; extents are measured
  // against exactly those.
  auto f = [](const Vec3& v) { return Vec3(v.cast<float>().cast<double>()); };
  const Box oriented = measure(f(a0), f(a1), f(a0.cross(a1)));
  const Box aligned = measure(Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ());
  // The smaller box (by surface area) bounds tighter; high in the tree,
  // where patches curve, the axis-aligned one can win.
  auto area = [](const Box& b) { return b.h[0] * b.h[1] + b.h[1] * b.h[2] + b.h[2] * b.h[0]; };
  return area(aligned) <= area(oriented) ? aligned : oriented;
}

void ObbTree::set_lane(NodePair& n, int j, const Box& b) const {
  for (int k = 0; k < 3; ++k) {
    n.ax[k][j] = static_cast<float>(b.axis[k].x());  // exact: fit() rounded them
    n.ay[k][j] = static_cast<float>(b.axis[k].y());
    n.az[k][j] = static_cast<float>(b.axis[k].z());
    // Outward: the float interval [c - h, c + h] must hold the double one.
    const float c = static_cast<float>(b.c[k]);
    const double need = b.h[k] + std::abs(b.c[k] - static_cast<double>(c));
    float h = static_cast<float>(need);
    while (static_cast<double>(h) < need) h = std::nextafter(h, std::numeric_limits<float>::infinity());
    n.c[k][j] = c;
    n.h[k][j] = h;
  }
}

// Builds the node for perm[begin, end) into lane `lane` of pair `pair`
// (kRoot: the root). Returns the subtree's depth.
uint32_t ObbTree::build(uint32_t pair, int lane, uint32_t begin, uint32_t end, std::vector<uint32_t>& perm,
                        const std::vector<Vec3>& centroids, uint32_t level) {
  const Box box = fit(perm.data() + begin, end - begin);
  uint32_t first = 0, count = 0, d = level;
  if (end - begin <= kLeafSize) {
    first = static_cast<uint32_t>(leaf_ids_.size());
    count = end - begin;
    for (uint32_t i = begin; i < end; ++i) {
      slot_of_[perm[i]] = static_cast<uint32_t>(leaf_ids_.size());
      slot_leaf_.push_back(pair == kRoot ? kRoot : 2 * pair + static_cast<uint32_t>(lane));
      leaf_ids_.push_back(perm[i]);
      slots_.push_back(Slot{mesh_->corners(perm[i]), {kNone, kNone, kNone}});
    }
  } else {
    // Median split along the longest extent of the centroids.
    Vec3 lo = centroids[perm[begin]], hi = lo;
    for (uint32_t i = begin + 1; i < end; ++i) {
      lo = lo.cwiseMin(centroids[perm[i]]);
      hi = hi.cwiseMax(centroids[perm[i]]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(perm.begin() + begin, perm.begin() + mid, perm.begin() + end,
                     [&](uint32_t a, uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
    first = static_cast<uint32_t>(pairs_.size());
    pairs_.emplace_back();
    parent_.push_back(pair == kRoot ? kRoot : 2 * pair + static_cast<uint32_t>(lane));
    d = std::max(build(first, 0, begin, mid, perm, centroids, level + 1),
                 build(first, 1, mid, end, perm, centroids, level + 1));
  }
  if (pair == kRoot) {
    root_box_ = box;
    root_first_ = first;
    root_count_ = count;
  } else {
    NodePair& n = pairs_[pair];  // after the recursion: pairs_ may have grown
    set_lane(n, lane, box);
    n.child[lane] = first | (count << kCountShift);
  }
  return d;
}

struct ObbTree::Query {
  const Vec3& p;
  double eps;
  double radius;
  uint32_t best_slot;  // kNone: nothing yet
  PointTriangleResult& best;
  double limit2 = 0;
  uint32_t tested = 0;

  Query(const ObbTree& tree, const Vec3& q, double r, uint32_t slot, PointTriangleResult& b)
      : p(q),
        // Rounding allowance of the box tests (see the header).
        eps(1e-14 * (tree.mesh_->max_abs_coordinate() + q.cwiseAbs().maxCoeff()) + 1e-300),
        radius(r), best_slot(slot), best(b) {
    update_limit();
  }
  void update_limit() noexcept {
    const double d = std::min(radius, std::sqrt(best.dist2));
    limit2 = d < std::numeric_limits<double>::max() ? (1 + 1e-6) * (d + eps) * (d + eps)
                                                     : std::numeric_limits<double>::infinity();
  }
};

inline void ObbTree::bounds(const NodePair& n, const Vec3& p, double b2[2]) const noexcept {
#if defined(__SSE2__)
  // Both lanes in one register (SSE2 is part of x86-64).
  auto load = [](const float (&two)[2]) {
    return _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(two))));
  };
  const __m128d px = _mm_set1_pd(p.x()), py = _mm_set1_pd(p.y()), pz = _mm_set1_pd(p.z());
  const __m128d sign = _mm_set1_pd(-0.0), zero = _mm_setzero_pd();
  __m128d s = zero;
  for (int k = 0; k < 3; ++k) {
    __m128d t = _mm_mul_pd(px, load(n.ax[k]));
    t = _mm_add_pd(t, _mm_mul_pd(py, load(n.ay[k])));
    t = _mm_add_pd(t, _mm_mul_pd(pz, load(n.az[k])));
    t = _mm_sub_pd(t, load(n.c[k]));
    const __m128d e = _mm_max_pd(_mm_sub_pd(_mm_andnot_pd(sign, t), load(n.h[k])), zero);
    s = _mm_add_pd(s, _mm_mul_pd(e, e));
  }
  _mm_storeu_pd(b2, s);
#else
  for (int j = 0; j < 2; ++j) {
    double s = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = p.x() * double(n.ax[k][j]) + p.y() * double(n.ay[k][j]) + p.z() * double(n.az[k][j]) -
                       double(n.c[k][j]);
      const double e = std::max(std::abs(t) - double(n.h[k][j]), 0.0);
      s += e * e;
    }
    b2[j] = s;
  }
#endif
}

void ObbTree::test_leaf(uint32_t first, uint32_t count, Query& q) const noexcept {
  for (uint32_t i = first; i < first + count; ++i) {
    if (i == q.best_slot) continue;  // already the candidate
    const PointTriangleResult r = closest_on_triangle(q.p, slots_[i].rec);
    ++q.tested;
    if (r.dist2 < q.best.dist2) {
      q.best = r;
      q.best_slot = i;
      q.update_limit();
    }
  }
}

// Searches the subtree (first, count) whose box is b2 away, nearest first.
void ObbTree::descend(uint32_t first, uint32_t count, double b2, Query& q) const noexcept {
  struct Entry {
    uint32_t first, count;
    double b2;
  };
  Entry stack[kStackSize];
  uint32_t sp = 0;
  // Misses on new parts of the tree dominate near the surface: ask for a
  // child's data as soon as it is pushed, so the far child's lines arrive
  // while the near one is searched.
  auto prefetch = [this](const Entry& e) {
    const char* a = e.count > 0 ? reinterpret_cast<const char*>(&slots_[e.first])
                                : reinterpret_cast<const char*>(&pairs_[e.first]);
    const size_t bytes = e.count > 0 ? e.count * sizeof(Slot) : sizeof(NodePair);
    for (size_t o = 0; o < bytes; o += 64) __builtin_prefetch(a + o);
  };
  stack[sp++] = {first, count, b2};
  while (sp > 0) {
    const Entry e = stack[--sp];
    if (e.b2 > q.limit2) continue;
    if (e.count > 0) {
      test_leaf(e.first, e.count, q);
      continue;
    }
    const NodePair& n = pairs_[e.first];
    double b[2];
    bounds(n, q.p, b);
    const int near = b[0] <= b[1] ? 0 : 1, far = 1 - near;
    // Far below near: the nearer child is searched first and shrinks the limit.
    if (b[far] <= q.limit2) {
      stack[sp++] = {child_first(n.child[far]), child_count(n.child[far]), b[far]};
      prefetch(stack[sp - 1]);
    }
    if (b[near] <= q.limit2) {
      stack[sp++] = {child_first(n.child[near]), child_count(n.child[near]), b[near]};
      prefetch(stack[sp - 1]);
    }
  }
}

uint32_t ObbTree::nearest(const Vec3& p, double radius, uint32_t& best_t, PointTriangleResult& best) const noexcept {
  if (slots_.empty()) return 0;
  Query q(*this, p, radius, best_t < slot_of_.size() ? slot_of_[best_t] : kNone, best);
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max(std::abs(p.dot(root_box_.axis[k]) - root_box_.c[k]) - root_box_.h[k], 0.0);
    s += e * e;
  }
  if (s <= q.limit2) descend(root_first_, root_count_, s, q);
  if (q.best_slot != kNone) best_t = leaf_ids_[q.best_slot];
  return q.tested;
}

// Every triangle is in slot s's leaf or below a sibling of one of the
// leaf's ancestors: test the leaf, then each sibling on the way up.
void ObbTree::climb(uint32_t s, Query& q) const noexcept {
  const uint32_t leaf = slot_leaf_[s];
  if (leaf == kRoot) {  // the whole tree is one leaf
    test_leaf(root_first_, root_count_, q);
    return;
  }
  uint32_t pair = leaf / 2;
  int lane = static_cast<int>(leaf % 2);
  test_leaf(child_first(pairs_[pair].child[lane]), child_count(pairs_[pair].child[lane]), q);
  while (true) {
    const NodePair& n = pairs_[pair];
    double b[2];
    bounds(n, q.p, b);
    const int sibling = 1 - lane;
    const uint32_t c = n.child[sibling];
    if (b[sibling] <= q.limit2) descend(child_first(c), child_count(c), b[sibling], q);
    const uint32_t up = parent_[pair];
    if (up == kRoot) break;
    pair = up / 2;
    lane = static_cast<int>(up % 2);
  }
}

uint32_t ObbTree::search_from(const Vec3& p, uint32_t& best_t, PointTriangleResult& best) const noexcept {
  if (slots_.empty()) return 0;
  if (best_t >= slot_of_.size()) return nearest(p, std::numeric_limits<double>::infinity(), best_t, best);
  Query q(*this, p, std::numeric_limits<double>::infinity(), slot_of_[best_t], best);
  climb(q.best_slot, q);
  best_t = leaf_ids_[q.best_slot];
  return q.tested;
}

// Point location by walking: step across the edge on whose far side the
// query's projection onto the current triangle's plane lies (the most
// negative barycentric), until the projection is inside. One neighbour
// load and two dot products per step; no exact tests on the way.
int ObbTree::locate(const Vec3& p, uint32_t& s, int max_steps) const noexcept {
  int steps = 0;
  uint32_t prev = kNone;
  while (steps < max_steps) {
    const Slot& cur = slots_[s];
    const TriangleRecord& t = cur.rec;
    if (t.inv_area2 == 0) break;  // sliver: no reliable plane
    const Vec3 ap = p - t.v[0];
    const double d1 = (t.v[1] - t.v[0]).dot(ap), d2 = (t.v[2] - t.v[0]).dot(ap);
    const double v = (t.d11 * d1 - t.d01 * d2) * t.inv_area2;
    const double w = (t.d00 * d2 - t.d01 * d1) * t.inv_area2;
    const double u = 1 - v - w;
    // Edge opposite the most negative coordinate: a -> edge 1, b -> 2, c -> 0.
    int e;
    if (u <= v && u <= w) e = u < 0 ? 1 : -1;
    else if (v <= w) e = v < 0 ? 2 : -1;
    else e = w < 0 ? 0 : -1;
    if (e < 0) break;
    const uint32_t n = cur.nb[e];
    if (n == kNone || n == prev) break;  // boundary, or oscillating across one edge
    prev = s;
    s = n;
    ++steps;
  }
  return steps;
}

ObbTree::Refined ObbTree::refine(const Vec3& p, uint32_t& t, PointTriangleResult& r,
                                 int max_walk_steps) const noexcept {
  Refined out;
  if (slots_.empty() || t >= slot_of_.size()) return out;
  uint32_t s = slot_of_[t];
  out.walk_steps = locate(p, s, max_walk_steps);
  r = closest_on_triangle(p, slots_[s].rec);
  Query q(*this, p, std::numeric_limits<double>::infinity(), s, r);
  climb(s, q);
  out.corrected = q.best_slot != s;
  t = leaf_ids_[q.best_slot];
  return out;
}

}  // namespace vfix::geometry
