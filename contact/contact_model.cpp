#include "contact/contact_model.hpp"

#include <algorithm>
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
  node_stamp_.assign(num_nodes_, 0);
  edge_stamp_.assign(edges_.size(), 0);
}

void ContactModel::set_params(const ContactParams& p) {
  p.validate();
  if (p.exclude_rings != params_.exclude_rings)
    throw std::invalid_argument("ContactModel::set_params: exclude_rings cannot change after construction");
  params_ = p;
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

void ContactModel::compute_boxes(const double* x) {
  const double h = params_.thickness;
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

void ContactModel::broad_phase_hash(const double* x) {
  const double h = params_.thickness;
  compute_boxes(x);
  if (!(std::isfinite(stats_.cell_size)))
    throw std::invalid_argument("ContactModel::add_forces: non-finite positions");
  // point-triangle: nodes (points) in the hash, queried with each triangle's box inflated by h*
  node_hash_.build(x, static_cast<std::size_t>(num_nodes_), stats_.cell_size);
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t) {
    const Box& q = tri_boxes_[t];
    const std::uint64_t id = ++stamp_;
    node_hash_.query(q, [&](int a) {
      if (node_stamp_[a] == id) return;
      node_stamp_[a] = id;
      if (excluded_node_triangle(a, t)) return;
      pt_candidates_.push_back({a, t});
    });
  }
  // edge-edge: edge midpoints in the hash. Edge g's box overlaps edge e's box inflated by h*
  // only if g's midpoint lies in e's box inflated by h* + the largest half extent of an edge
  // box (per axis); the exact box test follows. Each pair once (second > first).
  edge_hash_.build(edge_mid_.data(), edges_.size(), stats_.cell_size);
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    Box q = edge_boxes_[e], reach = q;
    for (int m = 0; m < 3; ++m) {
      q.lo[m] -= h, q.hi[m] += h;
      reach.lo[m] = q.lo[m] - edge_half_extent_[m], reach.hi[m] = q.hi[m] + edge_half_extent_[m];
    }
    const std::uint64_t id = ++stamp_;
    edge_hash_.query(reach, [&](int g) {
      if (g <= e || edge_stamp_[g] == id) return;
      edge_stamp_[g] = id;
      if (!overlap(edge_boxes_[g], q) || excluded_edge_edge(e, g)) return;
      ee_candidates_.push_back({e, g});
    });
  }
}

void ContactModel::broad_phase_brute(const double* x) {
  const double h = params_.thickness;
  compute_boxes(x);
  stats_.cell_size = 0;
  for (int t = 0; t < static_cast<int>(triangles_.size()); ++t)
    for (int a = 0; a < num_nodes_; ++a) {
      const Box& b = tri_boxes_[t];
      const double* p = x + 3 * a;
      if (p[0] >= b.lo[0] && p[0] <= b.hi[0] && p[1] >= b.lo[1] && p[1] <= b.hi[1] && p[2] >= b.lo[2] &&
          p[2] <= b.hi[2] && !excluded_node_triangle(a, t))
        pt_candidates_.push_back({a, t});
    }
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    Box q = edge_boxes_[e];
    for (int m = 0; m < 3; ++m) q.lo[m] -= h, q.hi[m] += h;
    for (int g = e + 1; g < static_cast<int>(edges_.size()); ++g)
      if (overlap(edge_boxes_[g], q) && !excluded_edge_edge(e, g)) ee_candidates_.push_back({e, g});
  }
}

void ContactModel::add_forces(const double* x, const double* v, double* f) {
  const double h = params_.thickness, k = params_.stiffness, zeta = params_.damping_ratio;
  const double mu = params_.friction, v_eps = params_.friction_velocity;
  if (v != nullptr && zeta > 0 && inv_mass_.empty())
    throw std::logic_error("ContactModel::add_forces: damping_ratio > 0 needs nodal masses (call set_masses)");
  const ContactStats zero;
  stats_ = zero;
  active_.clear();
  pt_candidates_.clear();
  ee_candidates_.clear();
  const auto t0 = clock_type::now();
  if (params_.broad_phase == BroadPhase::brute_force)
    broad_phase_brute(x);
  else
    broad_phase_hash(x);
  stats_.point_triangle_candidates = pt_candidates_.size();
  stats_.edge_edge_candidates = ee_candidates_.size();
  const auto t1 = clock_type::now();
  stats_.broad_phase_seconds = std::chrono::duration<double>(t1 - t0).count();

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

  PointTriangleProximity pt;
  for (const auto& c : pt_candidates_) {
    const auto& tri = triangles_[c[1]];
    if (!point_triangle_proximity(x + 3 * c[0], x + 3 * tri[0], x + 3 * tri[1], x + 3 * tri[2], h,
                                  params_.inside_tolerance, pt))
      continue;
    nodes[0] = c[0], nodes[1] = tri[0], nodes[2] = tri[1], nodes[3] = tri[2];
    in.alpha[0] = 1, in.alpha[1] = -pt.w[0], in.alpha[2] = -pt.w[1], in.alpha[3] = -pt.w[2];
    for (int m = 0; m < 3; ++m) in.normal[m] = pt.normal[m];
    apply(pt.distance);
    ++stats_.point_triangle_pairs;
    active_.push_back({PairKind::point_triangle, c[0], c[1], pt.distance, out.normal_force});
  }
  EdgeEdgeProximity ee;
  for (const auto& c : ee_candidates_) {
    const auto& p = edges_[c[0]];
    const auto& q = edges_[c[1]];
    if (!edge_edge_proximity(x + 3 * p[0], x + 3 * p[1], x + 3 * q[0], x + 3 * q[1], h, ee)) continue;
    nodes[0] = p[0], nodes[1] = p[1], nodes[2] = q[0], nodes[3] = q[1];
    in.alpha[0] = 1 - ee.s, in.alpha[1] = ee.s, in.alpha[2] = -(1 - ee.t), in.alpha[3] = -ee.t;
    for (int m = 0; m < 3; ++m) in.normal[m] = ee.normal[m];
    apply(ee.distance);
    ++stats_.edge_edge_pairs;
    active_.push_back({PairKind::edge_edge, c[0], c[1], ee.distance, out.normal_force});
  }
  stats_.narrow_phase_seconds = seconds_since(t1);
}

}  // namespace contact
