#include "contact/contact_model.hpp"

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace contact {

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

}  // namespace

ContactModel::ContactModel(const geometry::Mesh& mesh, ContactParams params) : params_(params) {
  params_.validate();
  num_nodes_ = mesh.num_nodes();
  triangles_ = mesh.triangles;
  for (std::size_t t = 0; t < triangles_.size(); ++t)
    for (int v : triangles_[t])
      if (v < 0 || v >= num_nodes_)
        throw std::invalid_argument("ContactModel: triangle " + std::to_string(t) + " refers to node " +
                                    std::to_string(v) + " of " + std::to_string(num_nodes_));
  edges_ = geometry::unique_edges(mesh);
  if (params_.exclude_rings > 0) {
    // adjacency, then breadth-first search to depth exclude_rings from every node
    std::vector<std::vector<int>> adj(num_nodes_);
    for (const auto& e : edges_) {
      adj[e[0]].push_back(e[1]);
      adj[e[1]].push_back(e[0]);
    }
    ring_start_.assign(num_nodes_ + 1, 0);
    std::vector<int> depth(num_nodes_, -1), frontier, next, reached;
    for (int a = 0; a < num_nodes_; ++a) {
      reached.assign(1, a);
      depth[a] = 0;
      frontier.assign(1, a);
      for (int r = 1; r <= params_.exclude_rings && !frontier.empty(); ++r) {
        next.clear();
        for (int u : frontier)
          for (int w : adj[u])
            if (depth[w] < 0) depth[w] = r, next.push_back(w), reached.push_back(w);
        frontier.swap(next);
      }
      for (int u : reached) depth[u] = -1;
      std::sort(reached.begin(), reached.end());
      ring_nodes_.insert(ring_nodes_.end(), reached.begin(), reached.end());
      ring_start_[a + 1] = static_cast<int>(ring_nodes_.size());
    }
  }
}

void ContactModel::set_params(const ContactParams& p) {
  p.validate();
  if (p.exclude_rings != params_.exclude_rings)
    throw std::invalid_argument("ContactModel::set_params: exclude_rings cannot change after construction");
  params_ = p;
  candidates_valid_ = false;
}

void ContactModel::set_masses(const std::vector<double>& m) {
  if (static_cast<int>(m.size()) != num_nodes_)
    throw std::invalid_argument("ContactModel::set_masses: " + std::to_string(m.size()) + " masses for " +
                                std::to_string(num_nodes_) + " nodes");
  inv_mass_.resize(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!(m[i] > 0))
      throw std::invalid_argument("ContactModel::set_masses: mass of node " + std::to_string(i) +
                                  " must be > 0 (+infinity for a fixed node)");
    inv_mass_[i] = std::isinf(m[i]) ? 0.0 : 1.0 / m[i];
  }
}

bool ContactModel::within_rings(int a, int b) const {
  const auto first = ring_nodes_.begin() + ring_start_[a], last = ring_nodes_.begin() + ring_start_[a + 1];
  return std::binary_search(first, last, b);
}

bool ContactModel::excluded_node_triangle(int a, int t) const {
  const auto& tri = triangles_[t];
  if (params_.exclude_rings == 0) return tri[0] == a || tri[1] == a || tri[2] == a;
  return within_rings(a, tri[0]) || within_rings(a, tri[1]) || within_rings(a, tri[2]);
}

bool ContactModel::excluded_edge_edge(int e, int g) const {
  const auto& p = edges_[e];
  const auto& q = edges_[g];
  if (params_.exclude_rings == 0) return p[0] == q[0] || p[0] == q[1] || p[1] == q[0] || p[1] == q[1];
  return within_rings(p[0], q[0]) || within_rings(p[0], q[1]) || within_rings(p[1], q[0]) ||
         within_rings(p[1], q[1]);
}

// Triangle boxes inflated by `inflation`, raw edge boxes, edge midpoints, the largest edge half
// extent per axis and the hash cell size.
void ContactModel::compute_boxes(const double* x, double inflation) {
  const double h = inflation;
  tri_boxes_.resize(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const double* a = x + 3 * triangles_[t][0];
    const double* b = x + 3 * triangles_[t][1];
    const double* c = x + 3 * triangles_[t][2];
    Box& bx = tri_boxes_[t];
    for (int m = 0; m < 3; ++m) {
      bx.lo[m] = std::min(a[m], std::min(b[m], c[m])) - h;
      bx.hi[m] = std::max(a[m], std::max(b[m], c[m])) + h;
    }
  }
  edge_boxes_.resize(edges_.size());
  edge_mid_.resize(3 * edges_.size());
  for (double& e : edge_half_extent_) e = 0;
  double length_sum = 0;
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const double* a = x + 3 * edges_[e][0];
    const double* b = x + 3 * edges_[e][1];
    Box& bx = edge_boxes_[e];
    double l2 = 0;
    for (int m = 0; m < 3; ++m) {
      bx.lo[m] = std::min(a[m], b[m]);
      bx.hi[m] = std::max(a[m], b[m]);
      l2 += (b[m] - a[m]) * (b[m] - a[m]);
      edge_mid_[3 * e + m] = 0.5 * (a[m] + b[m]);
      edge_half_extent_[m] = std::max(edge_half_extent_[m], 0.5 * (bx.hi[m] - bx.lo[m]));
    }
    length_sum += std::sqrt(l2);
  }
  const double mean_edge = edges_.empty() ? 0.0 : length_sum / edges_.size();
  stats_.cell_size = params_.cell_factor * std::max(h, mean_edge);
}

// Candidates: node a and triangle t if x_a lies in t's box inflated by r; edges e < g if g's
// box overlaps e's box inflated by r (r = h* for skin = 0, else h* + skin + rounding slack).
void ContactModel::broad_phase_hash(const double* x, double r) {
  compute_boxes(x, r);
  if (!(std::isfinite(stats_.cell_size)))
    throw std::invalid_argument("ContactModel::add_forces: non-finite positions");
  // Point index: a dense uniform grid over the bounding box (contiguous x-rows), or the spatial
  // hash if the box is too sparse for <= max_cells cells (e.g. far-apart parts). Both report
  // every point inside a query box exactly once (no stamps).
  const bool rings = params_.exclude_rings > 0;
  auto max_cells = [](std::size_t n) { return 8 * n + 4096; };
  // point-triangle: nodes queried with each triangle's inflated box
  auto collect_pt = [&](const auto& query) {
    for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) {
      const auto& tri = triangles_[t];
      query(tri_boxes_[t], [&](int a) {
        if (rings ? excluded_node_triangle(a, t) : (tri[0] == a || tri[1] == a || tri[2] == a)) return;
        pt_candidates_.push_back({a, t, {tri[0], tri[1], tri[2]}});
      });
    }
  };
  if (node_grid_.build(x, static_cast<std::size_t>(num_nodes_), stats_.cell_size, max_cells(num_nodes_))) {
    collect_pt([&](const Box& q, auto&& visit) { node_grid_.query(q, visit); });
  } else {
    node_hash_.build(x, static_cast<std::size_t>(num_nodes_), stats_.cell_size);
    collect_pt([&](const Box& q, auto&& visit) { node_hash_.query_once(q, visit); });
  }
  // edge-edge: edge midpoints in the index. Edge g's box overlaps edge e's box inflated by r
  // only if g's midpoint lies in e's box inflated by r + the largest half extent of an edge
  // box (per axis); the exact box test follows. Each pair once (second > first).
  auto collect_ee = [&](const auto& query) {
    for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
      Box q = edge_boxes_[e], reach = q;
      for (int m = 0; m < 3; ++m) {
        q.lo[m] -= r, q.hi[m] += r;
        reach.lo[m] = q.lo[m] - edge_half_extent_[m], reach.hi[m] = q.hi[m] + edge_half_extent_[m];
      }
      const auto& pe = edges_[e];
      query(reach, [&](int g) {
        if (g <= e || !overlap(edge_boxes_[g], q)) return;
        const auto& pg = edges_[g];
        if (rings ? excluded_edge_edge(e, g)
                  : (pe[0] == pg[0] || pe[0] == pg[1] || pe[1] == pg[0] || pe[1] == pg[1]))
          return;
        ee_candidates_.push_back({e, g, {pe[0], pe[1]}, {pg[0], pg[1]}});
      });
    }
  };
  if (edge_grid_.build(edge_mid_.data(), edges_.size(), stats_.cell_size, max_cells(edges_.size()))) {
    collect_ee([&](const Box& q, auto&& visit) { edge_grid_.query(q, visit); });
  } else {
    edge_hash_.build(edge_mid_.data(), edges_.size(), stats_.cell_size);
    collect_ee([&](const Box& q, auto&& visit) { edge_hash_.query_once(q, visit); });
  }
  stats_.used_hash_fallback = node_grid_.num_cells() == 0 && num_nodes_ > 0;
}

void ContactModel::broad_phase_brute(const double* x, double r) {
  compute_boxes(x, r);
  stats_.cell_size = 0;
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) {
    const auto& tri = triangles_[t];
    for (int a = 0; a < num_nodes_; ++a) {
      const Box& b = tri_boxes_[t];
      const double* p = x + 3 * a;
      if (p[0] >= b.lo[0] && p[0] <= b.hi[0] && p[1] >= b.lo[1] && p[1] <= b.hi[1] && p[2] >= b.lo[2] &&
          p[2] <= b.hi[2] && !excluded_node_triangle(a, t))
        pt_candidates_.push_back({a, t, {tri[0], tri[1], tri[2]}});
    }
  }
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    Box q = edge_boxes_[e];
    for (int m = 0; m < 3; ++m) q.lo[m] -= r, q.hi[m] += r;
    for (int g = e + 1; g < static_cast<int>(edges_.size()); ++g)
      if (overlap(edge_boxes_[g], q) && !excluded_edge_edge(e, g))
        ee_candidates_.push_back({e, g, {edges_[e][0], edges_[e][1]}, {edges_[g][0], edges_[g][1]}});
  }
}

void ContactModel::rebuild_candidates(const double* x, double inflation) {
  pt_candidates_.clear();
  ee_candidates_.clear();
  if (params_.broad_phase == BroadPhase::brute_force)
    broad_phase_brute(x, inflation);
  else
    broad_phase_hash(x, inflation);
  ++rebuilds_;
  stats_.broad_phase_rebuilt = true;
}

// max over nodes and axes of |x - x_rebuild| (NaN positions give NaN)
double ContactModel::displacement_since_rebuild(const double* x) const {
  const double* x0 = x_rebuild_.data();
  const std::size_t n = x_rebuild_.size();
  double d = 0;
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    const double di = std::abs(x[i] - x0[i]);
    d = di > d ? di : d;
    finite &= di == di;
  }
  return finite ? d : std::numeric_limits<double>::quiet_NaN();
}

// Narrow phase over the candidate list. Filter (skin > 0): a stored candidate is first tested
// with the broad-phase box criterion at the current positions and the inflation h* (the same
// floating-point expressions as compute_boxes/overlap), so that exactly the candidates of a
// rebuild at x reach the proximity kernels; the box test is also the cheap early-out.
template <bool Filter>
void ContactModel::narrow_phase(const double* x, const double* v, double* f) {
  const double h = params_.thickness, k = params_.stiffness, zeta = params_.damping_ratio;
  const double mu = params_.friction, v_eps = params_.friction_velocity, tol = params_.inside_tolerance;
  PairInput in;
  PairForce out;
  int nodes[4];
  auto apply = [&](double distance) {
    for (int i = 0; i < 4; ++i) {
      in.v[i] = v != nullptr ? v + 3 * nodes[i] : nullptr;
      in.inv_mass[i] = inv_mass_.empty() ? 0.0 : inv_mass_[nodes[i]];
    }
    in.overlap = h - distance;
    pair_force(in, k, zeta, mu, v_eps, out);
    for (int i = 0; i < 4; ++i)
      for (int m = 0; m < 3; ++m) f[3 * nodes[i] + m] += out.force[i][m];
    stats_.penalty_energy += out.energy;
    stats_.dissipated_power += out.dissipated_power;
    stats_.friction_power += out.friction_power;
    stats_.max_penetration = std::max(stats_.max_penetration, in.overlap / h);
    stats_.max_normal_force = std::max(stats_.max_normal_force, out.normal_force);
  };

  std::size_t n_pt = 0, n_ee = 0;
  PointTriangleProximity pt;
  for (const PtCandidate& c : pt_candidates_) {
    const double* a = x + 3 * c.node;
    const double* xi = x + 3 * c.tri[0];
    const double* xj = x + 3 * c.tri[1];
    const double* xk = x + 3 * c.tri[2];
    if (Filter) {
      bool in_box = true;
      for (int m = 0; m < 3; ++m)
        in_box &= (a[m] >= std::min(xi[m], std::min(xj[m], xk[m])) - h) &
                  (a[m] <= std::max(xi[m], std::max(xj[m], xk[m])) + h);
      if (!in_box) continue;
    }
    ++n_pt;
    if (!point_triangle_proximity(a, xi, xj, xk, h, tol, pt)) continue;
    nodes[0] = c.node, nodes[1] = c.tri[0], nodes[2] = c.tri[1], nodes[3] = c.tri[2];
    in.alpha[0] = 1, in.alpha[1] = -pt.w[0], in.alpha[2] = -pt.w[1], in.alpha[3] = -pt.w[2];
    for (int m = 0; m < 3; ++m) in.normal[m] = pt.normal[m];
    apply(pt.distance);
    ++stats_.point_triangle_pairs;
    active_.push_back({PairKind::point_triangle, c.node, c.triangle, pt.distance, out.normal_force});
  }
  EdgeEdgeProximity ee;
  for (const EeCandidate& c : ee_candidates_) {
    const double* p0 = x + 3 * c.p[0];
    const double* p1 = x + 3 * c.p[1];
    const double* q0 = x + 3 * c.q[0];
    const double* q1 = x + 3 * c.q[1];
    if (Filter) {
      // overlap(box(second), box(first) inflated by h)
      bool in_box = true;
      for (int m = 0; m < 3; ++m)
        in_box &= (std::min(q0[m], q1[m]) <= std::max(p0[m], p1[m]) + h) &
                  (std::min(p0[m], p1[m]) - h <= std::max(q0[m], q1[m]));
      if (!in_box) continue;
    }
    ++n_ee;
    if (!edge_edge_proximity(p0, p1, q0, q1, h, ee)) continue;
    nodes[0] = c.p[0], nodes[1] = c.p[1], nodes[2] = c.q[0], nodes[3] = c.q[1];
    in.alpha[0] = 1 - ee.s, in.alpha[1] = ee.s, in.alpha[2] = -(1 - ee.t), in.alpha[3] = -ee.t;
    for (int m = 0; m < 3; ++m) in.normal[m] = ee.normal[m];
    apply(ee.distance);
    ++stats_.edge_edge_pairs;
    active_.push_back({PairKind::edge_edge, c.first, c.second, ee.distance, out.normal_force});
  }
  stats_.point_triangle_candidates = n_pt;
  stats_.edge_edge_candidates = n_ee;
}

void ContactModel::add_forces(const double* x, const double* v, double* f) {
  const double h = params_.thickness, s = params_.skin, zeta = params_.damping_ratio;
  if (v != nullptr && zeta > 0 && inv_mass_.empty())
    throw std::logic_error("ContactModel::add_forces: damping_ratio > 0 needs nodal masses (call set_masses)");
  const double cell_size = stats_.cell_size;
  const bool fallback = stats_.used_hash_fallback;
  const ContactStats zero;
  stats_ = zero;
  active_.clear();
  const auto t0 = clock_type::now();
  bool filter = false;
  if (s == 0) {
    // rebuild every call with boxes inflated by h*: the list is exactly the candidate set
    rebuild_candidates(x, h);
    candidates_valid_ = false;
  } else {
    // Verlet list. Exactness (no candidate of a rebuild at x is missing from the stored list):
    // let X be the positions of the last rebuild and D = max_{i,m} |x_im - X_im| <= s/2 (else
    // we rebuild now). Every box bound (a min or max of node coordinates) moves by at most D
    // per axis, every node by at most D. Point-triangle: x_a,m >= min_j x_jm - h* for all m
    // implies X_a,m >= x_a,m - D >= min_j x_jm - h* - D >= min_j X_jm - h* - 2D
    // >= min_j X_jm - (h* + s), and likewise for the upper bound, so x_a inside t's box
    // inflated by h* at x implies X_a inside t's box inflated by h* + s at X. Edge-edge: per
    // axis, min(x_g) <= max(x_e) + h* implies min(X_g) - D <= max(X_e) + D + h*, i.e.
    // min(X_g) <= max(X_e) + h* + 2D <= max(X_e) + h* + s (the other bound alike). Exclusion
    // (rings) is static. So C_h*(x) is a subset of the stored C_{h*+s}(X); the narrow phase
    // re-applies the h* box test at x (Filter), hence the pairs reaching the kernels are exactly
    // C_h*(x), in another order. The rebuild inflates by h* + s + slack, slack = 16 eps
    // (max|X| + h* + s), which covers the rounding of the box bounds and of |x - X| (a few
    // ulps of the coordinates each). NaN positions force a rebuild (which throws).
    stats_.cell_size = cell_size;  // of the last rebuild
    stats_.used_hash_fallback = fallback;
    bool rebuild = !candidates_valid_ || x_rebuild_.size() != static_cast<std::size_t>(3 * num_nodes_);
    if (!rebuild) {
      stats_.max_displacement = displacement_since_rebuild(x);
      rebuild = !(stats_.max_displacement <= 0.5 * s);
    }
    if (rebuild) {
      double xmax = 0;
      for (int i = 0; i < 3 * num_nodes_; ++i) xmax = std::max(xmax, std::abs(x[i]));
      const double slack = 16 * DBL_EPSILON * (xmax + h + s);
      rebuild_candidates(x, h + s + slack);
      x_rebuild_.assign(x, x + 3 * num_nodes_);
      candidates_valid_ = true;
    }
    filter = true;
  }
  stats_.stored_point_triangle_candidates = pt_candidates_.size();
  stats_.stored_edge_edge_candidates = ee_candidates_.size();
  const auto t1 = clock_type::now();
  stats_.broad_phase_seconds = std::chrono::duration<double>(t1 - t0).count();
  if (filter)
    narrow_phase<true>(x, v, f);
  else
    narrow_phase<false>(x, v, f);
  stats_.narrow_phase_seconds = seconds_since(t1);
}

}  // namespace contact
