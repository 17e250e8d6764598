#include "register/nicp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "explore/point_grid.hpp"
#include "geometry/mesh.hpp"
#include "geometry/point_triangle.hpp"
#include "register/kd_tree.hpp"
#include "register/parallel.hpp"
#include "register/registration.hpp"

namespace vfix::reg {

namespace {

Points to_points(const std::vector<Vec3>& v) {
  Points p(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return p;
}

// The centres within `support` of q with their psi, sorted by centre index
// (the block accumulation below merges sorted lists).
struct Weight {
  int32_t k;
  double psi;
};
void weights_at(const KdTree& tree, const Vec3& q, double support, std::vector<Neighbour>& scratch,
                std::vector<Weight>& out) {
  scratch.clear();
  out.clear();
  tree.radius(q, support * support, scratch);
  for (const Neighbour& nb : scratch) {
    const double psi = wendland_c2(std::sqrt(nb.d2) / support);
    if (psi > 0) out.push_back({nb.index, psi});
  }
  std::sort(out.begin(), out.end(), [](const Weight& a, const Weight& b) { return a.k < b.k; });
}


// One scan point's pair: the material point y on the placed model under its
// closest point on the moved model, and the moved normal there.
struct Pair {
  Vec3 x, y, n;
  double distance = 0;
  bool valid = false;
};

}  // namespace

NicpField::NicpField(std::vector<Vec3> centres, std::vector<Vec3> vectors, double support)
    : centres_(std::move(centres)), vectors_(std::move(vectors)), support_(support) {
  if (centres_.size() != vectors_.size()) throw std::invalid_argument("nicp field: one vector per centre");
  if (!(support_ > 0)) throw std::invalid_argument("nicp field: support must be > 0");
  if (!centres_.empty()) tree_ = std::make_shared<const KdTree>(to_points(centres_));
}

Vec3 NicpField::displacement(const Vec3& g) const {
  Vec3 d = Vec3::Zero();
  if (!tree_) return d;
  std::vector<Neighbour> near;
  tree_->radius(g, support_ * support_, near);
  for (const Neighbour& nb : near) {
    const double psi = wendland_c2(std::sqrt(nb.d2) / support_);
    if (psi > 0) d += psi * vectors_[static_cast<std::size_t>(nb.index)];
  }
  return d;
}

double NicpField::max_amplitude() const noexcept {
  double m = 0;
  for (const Vec3& v : vectors_) m = std::max(m, v.norm());
  return m;
}

namespace {

struct Attempt {
  LocalFitResult r;
  double cost = INFINITY;  // mean over every scan point of min(d, cost_cap)^2 after the fit, m^2
};

// One fit from one placement of the model (`placed`, row for row the moving
// set).
Attempt fit_once(const LocalFitInput& in, const Points& placed, const NicpOptions& o) {
  Attempt at;
  LocalFitResult& r = at.r;
  const double rho = o.support;

  std::vector<Vec3> scan(static_cast<std::size_t>(in.fixed.rows()));
  for (Eigen::Index i = 0; i < in.fixed.rows(); ++i) scan[static_cast<std::size_t>(i)] = in.fixed.row(i).transpose();

  // The placed surface near the data: what the scan can be matched to.
  const explore::PointGrid near_surface(o.surface_reach, scan);
  const auto m = static_cast<std::size_t>(placed.rows());
  std::vector<int32_t> local(m, -1);
  std::vector<Vec3> base;
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3 p = placed.row(static_cast<Eigen::Index>(i)).transpose();
    if (!near_surface.any_within(p)) continue;
    local[i] = static_cast<int32_t>(base.size());
    base.push_back(p);
  }
  std::vector<geometry::Triangle> tris;
  for (const geometry::Triangle& t : in.triangles)
    if (local[t[0]] >= 0 && local[t[1]] >= 0 && local[t[2]] >= 0)
      tris.push_back({static_cast<uint32_t>(local[t[0]]), static_cast<uint32_t>(local[t[1]]),
                      static_cast<uint32_t>(local[t[2]])});
  if (tris.size() < 4) {
    r.error = "nicp: only " + std::to_string(tris.size()) + " model triangles lie within " +
              std::to_string(o.surface_reach * 1e3) +
              " mm of the data after the rigid start: is the scan of this model, in the same frame?";
    return at;
  }
  // The cut's boundary: a scan point whose closest point touches it has its
  // true partner beyond the cut, so it does not count.
  std::vector<uint8_t> boundary(base.size(), 0);
  {
    std::vector<uint64_t> edges;
    edges.reserve(3 * tris.size());
    for (const geometry::Triangle& t : tris)
      for (int e = 0; e < 3; ++e) {
        const uint64_t a = t[static_cast<std::size_t>(e)], b = t[static_cast<std::size_t>((e + 1) % 3)];
        edges.push_back(std::min(a, b) << 32 | std::max(a, b));
      }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i;
      while (j < edges.size() && edges[j] == edges[i]) ++j;
      if (j - i == 1) boundary[edges[i] >> 32] = boundary[edges[i] & 0xffffffffu] = 1;
      i = j;
    }
  }

  // The centres: the supported part of the placed model, thinned.
  std::vector<Vec3> centres;
  {
    const explore::PointGrid near_centre(o.centre_reach, scan);
    std::vector<Vec3> candidates;
    for (const Vec3& p : base)
      if (near_centre.any_within(p)) candidates.push_back(p);
    for (uint32_t k : explore::thin_points(candidates, o.spacing)) centres.push_back(candidates[k]);
  }
  const auto K = static_cast<int32_t>(centres.size());
  if (K < 1) {
    r.error = "nicp: no model vertex lies within " + std::to_string(o.centre_reach * 1e3) + " mm of the data";
    return at;
  }
  const KdTree centre_tree(to_points(centres));

  // The block pattern: centres closer than 2 rho can share a scan point;
  // neighbours (closer than 1.5 h) carry the membrane. Upper blocks (k <= l),
  // sorted by l within a row.
  std::vector<std::vector<int32_t>> row_cols(static_cast<std::size_t>(K));
  std::vector<std::vector<int32_t>> row_slot(static_cast<std::size_t>(K));
  std::vector<std::pair<int32_t, int32_t>> membrane_pairs;
  int32_t blocks = 0;
  {
    std::vector<Neighbour> near;
    const double nb2 = (1.5 * o.spacing) * (1.5 * o.spacing);
    for (int32_t k = 0; k < K; ++k) {
      near.clear();
      centre_tree.radius(centres[static_cast<std::size_t>(k)], 4 * rho * rho, near);
      std::vector<int32_t>& cols = row_cols[static_cast<std::size_t>(k)];
      for (const Neighbour& nb : near)
        if (nb.index >= k) {
          cols.push_back(nb.index);
          if (nb.index > k && nb.d2 < nb2) membrane_pairs.emplace_back(k, nb.index);
        }
      std::sort(cols.begin(), cols.end());
      std::vector<int32_t>& slots = row_slot[static_cast<std::size_t>(k)];
      for (std::size_t j = 0; j < cols.size(); ++j) slots.push_back(blocks++);
    }
  }
  auto slot_of = [&](int32_t k, int32_t l) {
    const std::vector<int32_t>& cols = row_cols[static_cast<std::size_t>(k)];
    const auto it = std::lower_bound(cols.begin(), cols.end(), l);
    return row_slot[static_cast<std::size_t>(k)][static_cast<std::size_t>(it - cols.begin())];
  };
  std::vector<int32_t> membrane_slot;
  for (const auto& [k, l] : membrane_pairs) membrane_slot.push_back(slot_of(k, l));

  // psi at the surface's vertices: they never move in the placed frame.
  std::vector<std::vector<Weight>> vertex_weights(base.size());
  {
    std::vector<Neighbour> scratch;
    for (std::size_t i = 0; i < base.size(); ++i) weights_at(centre_tree, base[i], rho, scratch, vertex_weights[i]);
  }

  // Each surface vertex's triangles (the one-ring), for the closest points.
  std::vector<uint32_t> ring_begin(base.size() + 1, 0), ring(3 * tris.size());
  for (const geometry::Triangle& t : tris)
    for (uint32_t k : t) ++ring_begin[k + 1];
  for (std::size_t i = 0; i < base.size(); ++i) ring_begin[i + 1] += ring_begin[i];
  {
    std::vector<uint32_t> fill(ring_begin.begin(), ring_begin.end() - 1);
    for (std::size_t f = 0; f < tris.size(); ++f)
      for (uint32_t k : tris[f]) ring[fill[k]++] = static_cast<uint32_t>(f);
  }
  Points moved_points(static_cast<Eigen::Index>(base.size()), 3);
  std::vector<Vec3> vertex_normals(base.size());
  std::vector<geometry::TriangleRecord> records(tris.size());

  std::vector<Vec3> v(static_cast<std::size_t>(K), Vec3::Zero());
  std::vector<Pair> pairs(scan.size());
  std::vector<double> block(9 * static_cast<std::size_t>(blocks));
  Eigen::VectorXd rhs(3 * K), solution(3 * K);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analysed = false;
  const int threads = std::max(1, in.options.threads);
  std::vector<Weight> w;
  std::vector<Neighbour> scratch;
  std::vector<double> kept_distances;
  std::size_t used = 0;
  double rms = 0;
  int iteration = 0;
  bool converged = false;
  auto match = [&] {
    // The moved surface. Its closest points come from the triangles around
    // the nearest moved vertex: exact wherever the nearest vertex is a corner
    // of the nearest triangle, which on a mesh of even triangles near the
    // surface is everywhere but a sliver's edge, and a rebuild of an OBB tree
    // each iteration would cost more than the rest of the fit.
    for (std::size_t i = 0; i < base.size(); ++i) {
      Vec3 p = base[i];
      for (const Weight& vw : vertex_weights[i]) p += vw.psi * v[static_cast<std::size_t>(vw.k)];
      moved_points.row(static_cast<Eigen::Index>(i)) = p.transpose();
    }
    std::fill(vertex_normals.begin(), vertex_normals.end(), Vec3::Zero());
    for (std::size_t f = 0; f < tris.size(); ++f) {
      const geometry::Triangle& t = tris[f];
      const Vec3 a = moved_points.row(t[0]).transpose(), b = moved_points.row(t[1]).transpose(),
                 c = moved_points.row(t[2]).transpose();
      records[f] = geometry::make_triangle_record(a, b, c);
      const Vec3 n = (b - a).cross(c - a);  // area-weighted
      for (uint32_t k : t) vertex_normals[k] += n;
    }
    for (Vec3& n : vertex_normals) n.normalize();
    const KdTree vertex_tree(moved_points);
    parallel_for(static_cast<Eigen::Index>(scan.size()), threads, 256,
                 [&](Eigen::Index begin, Eigen::Index end, int) {
                   for (Eigen::Index i = begin; i < end; ++i) {
                     Pair& p = pairs[static_cast<std::size_t>(i)];
                     p.x = scan[static_cast<std::size_t>(i)];
                     p.valid = false;
                     const Neighbour nv = vertex_tree.nearest(p.x);
                     if (nv.d2 > (o.max_distance + o.spacing) * (o.max_distance + o.spacing)) continue;
                     double best = INFINITY;
                     uint32_t best_t = 0;
                     geometry::PointTriangleResult best_r{};
                     const auto vi = static_cast<std::size_t>(nv.index);
                     for (uint32_t j = ring_begin[vi]; j < ring_begin[vi + 1]; ++j) {
                       const uint32_t f = ring[j];
                       const geometry::PointTriangleResult tr = geometry::closest_on_triangle(p.x, records[f]);
                       if (tr.dist2 < best) best = tr.dist2, best_t = f, best_r = tr;
                     }
                     if (!std::isfinite(best) || best > o.max_distance * o.max_distance) continue;
                     const geometry::Triangle& t = tris[best_t];
                     if (boundary[t[0]] || boundary[t[1]] || boundary[t[2]]) continue;
                     const double* bc = best_r.bary;
                     p.y = bc[0] * base[t[0]] + bc[1] * base[t[1]] + bc[2] * base[t[2]];
                     p.n = (bc[0] * vertex_normals[t[0]] + bc[1] * vertex_normals[t[1]] +
                            bc[2] * vertex_normals[t[2]]).normalized();
                     p.distance = std::sqrt(best);
                     p.valid = p.n.allFinite();
                   }
                 });
  };
  for (; iteration < o.iterations; ++iteration) {
    if (in.options.cancel && in.options.cancel->load(std::memory_order_relaxed)) {
      r.error = "cancelled";
      return at;
    }
    match();
    // Trim: the worst share of the valid pairs does not count.
    kept_distances.clear();
    for (const Pair& p : pairs)
      if (p.valid) kept_distances.push_back(p.distance);
    if (kept_distances.size() < 6) {
      r.error = "nicp: only " + std::to_string(kept_distances.size()) + " scan points lie within " +
                std::to_string(o.max_distance * 1e3) + " mm of the model after the rigid start";
      return at;
    }
    const auto keep = static_cast<std::size_t>(std::ceil((1 - o.trim) * static_cast<double>(kept_distances.size())));
    std::nth_element(kept_distances.begin(), kept_distances.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                     kept_distances.end());
    const double cut = kept_distances[keep - 1];

    // The normal equations for the whole v (linear once the pairs are fixed).
    std::fill(block.begin(), block.end(), 0.0);
    rhs.setZero();
    used = 0;
    double sum2 = 0;
    for (const Pair& p : pairs)
      if (p.valid && p.distance <= cut) ++used, sum2 += p.distance * p.distance;
    rms = std::sqrt(sum2 / static_cast<double>(used));
    const double per_point = 1.0 / static_cast<double>(used);
    for (const Pair& p : pairs) {
      if (!p.valid || p.distance > cut) continue;
      const Mat3 A = per_point * (p.n * p.n.transpose() + o.tangential_weight * Mat3::Identity());
      weights_at(centre_tree, p.y, rho, scratch, w);
      const Vec3 b = A * (p.x - p.y);
      for (std::size_t i = 0; i < w.size(); ++i) {
        const int32_t k = w[i].k;
        rhs.segment<3>(3 * k) += w[i].psi * b;
        const std::vector<int32_t>& cols = row_cols[static_cast<std::size_t>(k)];
        const std::vector<int32_t>& slots = row_slot[static_cast<std::size_t>(k)];
        std::size_t c = 0;
        for (std::size_t j = i; j < w.size(); ++j) {
          while (cols[c] < w[j].k) ++c;  // every pair sharing a point is in the pattern
          const double s = w[i].psi * w[j].psi;
          double* B = &block[9 * static_cast<std::size_t>(slots[c])];
          for (int e = 0; e < 9; ++e) B[e] += s * A.data()[e];
        }
      }
    }
    const double amp = o.amplitude / K, mem = o.membrane / K;
    for (int32_t k = 0; k < K; ++k) {
      double* B = &block[9 * static_cast<std::size_t>(row_slot[static_cast<std::size_t>(k)][0])];
      for (int e = 0; e < 3; ++e) B[4 * e] += amp;
    }
    for (std::size_t q = 0; q < membrane_pairs.size(); ++q) {
      const auto [k, l] = membrane_pairs[q];
      double* Bkk = &block[9 * static_cast<std::size_t>(row_slot[static_cast<std::size_t>(k)][0])];
      double* Bll = &block[9 * static_cast<std::size_t>(row_slot[static_cast<std::size_t>(l)][0])];
      double* Bkl = &block[9 * static_cast<std::size_t>(membrane_slot[q])];
      for (int e = 0; e < 3; ++e) Bkk[4 * e] += mem, Bll[4 * e] += mem, Bkl[4 * e] -= mem;
    }
    // The lower triangle, as SimplicialLDLT reads it: block (k, l), k <= l,
    // goes to rows 3l.., columns 3k.. transposed.
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(9 * static_cast<std::size_t>(blocks));
    for (int32_t k = 0; k < K; ++k) {
      const std::vector<int32_t>& cols = row_cols[static_cast<std::size_t>(k)];
      for (std::size_t c = 0; c < cols.size(); ++c) {
        const int32_t l = cols[c];
        const double* B = &block[9 * static_cast<std::size_t>(row_slot[static_cast<std::size_t>(k)][c])];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) {
            if (l == k && a > b) continue;
            // B is column-major (Mat3): B(a, b) = B[a + 3 b]; entry (3k+a, 3l+b) mirrored to (3l+b, 3k+a).
            triplets.emplace_back(3 * l + b, 3 * k + a, B[a + 3 * b]);
          }
      }
    }
    Eigen::SparseMatrix<double> H(3 * K, 3 * K);
    H.setFromTriplets(triplets.begin(), triplets.end());
    if (!analysed) {
      ldlt.analyzePattern(H);
      analysed = true;
    }
    ldlt.factorize(H);
    if (ldlt.info() != Eigen::Success) {
      r.error = "nicp: the normal equations are singular (amplitude prior " + std::to_string(o.amplitude) + ")";
      return at;
    }
    solution = ldlt.solve(rhs);
    double change = 0;
    for (int32_t k = 0; k < K; ++k) {
      const Vec3 nv = solution.segment<3>(3 * k);
      change = std::max(change, (nv - v[static_cast<std::size_t>(k)]).norm());
      v[static_cast<std::size_t>(k)] = nv;
    }
    if (!solution.allFinite()) {
      r.error = "nicp: the solve gave a non-finite field";
      return at;
    }
    if (change < o.tolerance) {
      converged = true;
      ++iteration;
      break;
    }
  }

  // The cost the placements are compared by: every scan point, the
  // unmatched ones at the cap.
  match();
  {
    double sum = 0;
    for (const Pair& p : pairs) {
      const double d = p.valid ? std::min(p.distance, o.cost_cap) : o.cost_cap;
      sum += d * d;
    }
    at.cost = sum / static_cast<double>(std::max<std::size_t>(1, pairs.size()));
  }
  NicpField field(std::move(centres), std::move(v), rho);
  const double amplitude = field.max_amplitude();
  r.field = std::make_shared<NicpLocalField>(std::move(field));
  r.iterations = iteration;
  r.converged = converged;
  r.fixed_used = used;
  r.moving_used = base.size();
  r.detail = "nicp: " + std::to_string(K) + " centres, " + std::to_string(used) + " pairs, residual " +
             std::to_string(rms * 1e3) + " mm, largest centre vector " + std::to_string(amplitude * 1e3) +
             " mm, " + std::to_string(iteration) + " iterations" + (converged ? "" : " (not converged)");
  r.ok = true;
  return at;
}

}  // namespace

LocalFitResult fit_nicp(const LocalFitInput& in) {
  LocalFitResult r;
  const NicpOptions o = in.options.nicp ? *in.options.nicp : NicpOptions{};
  if (!(o.spacing > 0 && o.support > 0 && o.centre_reach > 0 && o.surface_reach > 0 && o.trim >= 0 &&
        o.trim < 1 && o.iterations >= 1 && o.max_distance > 0)) {
    r.error = "nicp options: spacing, support, the reaches and max_distance must be > 0, trim in [0, 1), "
              "iterations >= 1";
    return r;
  }
  Attempt at = fit_once(in, in.placed, o);
  at.r.cost = at.cost;
  return at.r;
}

}  // namespace vfix::reg
