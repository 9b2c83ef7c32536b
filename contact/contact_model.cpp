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
  {
    // edge index of every triangle side (edges_ is sorted, i < j), triangle counts, weights
    auto edge_id = [&](int i, int j) {
      const std::array<int, 2> key = {std::min(i, j), std::max(i, j)};
      return static_cast<int>(std::lower_bound(edges_.begin(), edges_.end(), key) - edges_.begin());
    };
    std::vector<int> edge_tris(edges_.size(), 0), node_tris(num_nodes_, 0);
    std::vector<std::array<int, 2>> direction(edges_.size(), {0, 0});  // +1: traversed i -> j
    tri_edges_.resize(triangles_.size());
    edge_tris_.assign(edges_.size(), {-1, -1});
    for (std::size_t t = 0; t < triangles_.size(); ++t) {
      const auto& tri = triangles_[t];
      for (int m = 0; m < 3; ++m) {
        const int e = edge_id(tri[m], tri[(m + 1) % 3]);
        tri_edges_[t][m] = e;
        if (edge_tris[e] < 2) {
          edge_tris_[e][edge_tris[e]] = static_cast<int>(t);
          direction[e][edge_tris[e]] = tri[m] < tri[(m + 1) % 3] ? 1 : -1;
        }
        ++edge_tris[e];
        ++node_tris[tri[m]];
      }
    }
    edge_sign_.resize(edges_.size());
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      if (edge_tris[e] != 2) edge_tris_[e] = {-1, -1};  // boundary or non-manifold: always a crease
      edge_sign_[e] = -static_cast<double>(direction[e][0] * direction[e][1]);
    }
    edge_weight_.resize(edges_.size());
    vertex_weight_.assign(num_nodes_, 0.0);
    for (int v = 0; v < num_nodes_; ++v) vertex_weight_[v] = 1.0 - node_tris[v];
    for (std::size_t e = 0; e < edges_.size(); ++e) {
      edge_weight_[e] = 1.0 - edge_tris[e];
      vertex_weight_[edges_[e][0]] -= edge_weight_[e];
      vertex_weight_[edges_[e][1]] -= edge_weight_[e];
    }
  }
  {
    // ownership for the broad phase: each node and each edge is owned by the lowest-numbered
    // triangle that contains it; nodes of no triangle (cable nodes) are loose
    std::vector<char> node_seen(num_nodes_, 0), edge_seen(edges_.size(), 0);
    owned_.assign(triangles_.size(), Owned{});
    for (std::size_t t = 0; t < triangles_.size(); ++t)
      for (int m = 0; m < 3; ++m) {
        Owned& o = owned_[t];
        const int a = triangles_[t][m], e = tri_edges_[t][m];
        if (!node_seen[a]) node_seen[a] = 1, o.node[o.nodes++] = a;
        if (!edge_seen[e]) edge_seen[e] = 1, o.edge[o.edges++] = e;
      }
    for (int a = 0; a < num_nodes_; ++a)
      if (!node_seen[a]) loose_nodes_.push_back(a);
  }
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

// Triangle boxes inflated by `inflation` (the point-triangle test), edge boxes inflated by half
// of it (two such boxes overlap iff one edge's raw box, inflated by `inflation`, overlaps the
// other's raw box: the edge-edge test), and the boxes of the broad phase's tree: triangles and
// loose nodes inflated by half of it plus a rounding slack, so that the tree's overlaps include
// every pair either test passes however the sums round.
void ContactModel::compute_boxes(const double* x, double inflation) {
  const double h = inflation, half = 0.5 * inflation;
  double xmax = 0;
  for (int i = 0; i < 3 * num_nodes_; ++i) {  // a NaN, once met, stays
    const double v = std::abs(x[i]);
    xmax = v > xmax || v != v ? v : xmax;
  }
  const double tree_half = half + 8 * DBL_EPSILON * (xmax + h);
  tri_boxes_.resize(triangles_.size());
  tree_boxes_.resize(triangles_.size() + loose_nodes_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const double* a = x + 3 * triangles_[t][0];
    const double* b = x + 3 * triangles_[t][1];
    const double* c = x + 3 * triangles_[t][2];
    Box& bx = tri_boxes_[t];
    Box& tb = tree_boxes_[t];
    for (int m = 0; m < 3; ++m) {
      const double lo = std::min(a[m], std::min(b[m], c[m])), hi = std::max(a[m], std::max(b[m], c[m]));
      bx.lo[m] = lo - h, bx.hi[m] = hi + h;
      tb.lo[m] = lo - tree_half, tb.hi[m] = hi + tree_half;
    }
  }
  for (std::size_t k = 0; k < loose_nodes_.size(); ++k) {
    const double* a = x + 3 * loose_nodes_[k];
    Box& tb = tree_boxes_[triangles_.size() + k];
    for (int m = 0; m < 3; ++m) tb.lo[m] = a[m] - tree_half, tb.hi[m] = a[m] + tree_half;
  }
  edge_boxes_.resize(edges_.size());
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const double* a = x + 3 * edges_[e][0];
    const double* b = x + 3 * edges_[e][1];
    Box& bx = edge_boxes_[e];
    for (int m = 0; m < 3; ++m) {
      bx.lo[m] = std::min(a[m], b[m]) - half;
      bx.hi[m] = std::max(a[m], b[m]) + half;
    }
  }
  // a non-finite coordinate makes xmax NaN or infinite
  if (!std::isfinite(xmax) || !std::isfinite(tree_half))
    throw std::invalid_argument("ContactModel::add_forces: non-finite positions");
}

// The candidates in the order of the brute-force loops (point-triangle by triangle, then node;
// edge-edge by first, then second edge), whatever index found them: the forces are summed in
// that order, so the results do not depend on the broad phase or its tree's topology to the
// last bit. Counting sort by the leading index, insertion sort of the few entries that share it.
namespace {
template <class C, class Key>
void insertion_sort(C* begin, C* end, Key key) {
  for (C* i = begin + 1; i < end; ++i) {
    const C v = *i;
    C* j = i;
    for (; j > begin && key(*(j - 1)) > key(v); --j) *j = *(j - 1);
    *j = v;
  }
}
}  // namespace

// Counting sort of n candidates by key (in [0, num_keys)), then insertion sort of each key's
// few entries by the second index: the order of the brute-force loops.
template <class C, class Key, class Second>
void ContactModel::sort_candidates(std::vector<C>& list, std::vector<C>& scratch, std::size_t num_keys, Key key,
                                   Second second) {
  count_.assign(num_keys + 1, 0);
  for (const C& c : list) ++count_[key(c) + 1];
  for (std::size_t k = 0; k < num_keys; ++k) count_[k + 1] += count_[k];
  scratch.resize(list.size());
  for (const C& c : list) scratch[count_[key(c)]++] = c;
  list.swap(scratch);
  int begin = 0;  // count_[k] is now the end of key k's range
  for (std::size_t k = 0; k < num_keys; ++k) {
    const int end = count_[k];
    if (end - begin > 1) insertion_sort(list.data() + begin, list.data() + end, second);
    begin = end;
  }
}

// Candidates: node a and triangle t if x_a lies in t's box inflated by r; edges e < g if their
// boxes inflated by r/2 overlap (r = h* for skin = 0, else h* + skin + rounding slack); both
// found from the overlapping pairs of the tree of triangle boxes (and loose nodes) inflated by
// r/2. A node is tested against the triangles that meet the triangle owning it, an edge against
// the edges owned by the triangles that meet its owner: a node in t's box inflated by r lies in
// its owner's box, and that box inflated by r/2 meets t's inflated by r/2 (likewise for edges),
// so every candidate is found, and from one pair of triangles only (no duplicates).
void ContactModel::broad_phase_tree(const double* x, double r) {
  compute_boxes(x, r);
  tree_.update(tree_boxes_.data(), tree_boxes_.size());
  gather_slots(x);
  const bool rings = params_.exclude_rings > 0;
  const SlotNode* sn = slot_nodes_.data();
  const SlotEdge* se = slot_edges_.data();
  auto try_node = [&](const SlotNode& a, const Slot& t) {  // node a against triangle t
    const Box& b = t.box;
    const bool in = (a.p[0] >= b.lo[0]) & (a.p[0] <= b.hi[0]) & (a.p[1] >= b.lo[1]) & (a.p[1] <= b.hi[1]) &
                    (a.p[2] >= b.lo[2]) & (a.p[2] <= b.hi[2]);
    if (!in) return;
    if (rings ? excluded_node_triangle(a.id, t.triangle) : (t.nodes_of[0] == a.id || t.nodes_of[1] == a.id || t.nodes_of[2] == a.id))
      return;
    pt_candidates_.push_back({a.id, t.triangle, {t.nodes_of[0], t.nodes_of[1], t.nodes_of[2]}});
  };
  auto try_edges = [&](const SlotEdge& e, const SlotEdge& g) {
    if (!overlap(e.box, g.box)) return;
    if (rings ? excluded_edge_edge(e.id, g.id)
              : (e.p[0] == g.p[0] || e.p[0] == g.p[1] || e.p[1] == g.p[0] || e.p[1] == g.p[1]))
      return;
    if (e.id < g.id)
      ee_candidates_.push_back({e.id, g.id, {e.p[0], e.p[1]}, {g.p[0], g.p[1]}});
    else
      ee_candidates_.push_back({g.id, e.id, {g.p[0], g.p[1]}, {e.p[0], e.p[1]}});
  };
  const Slot* slot = slots_.data();
  tree_.for_each_overlapping_slot_pair([&](int i, int j) {
    const Slot& A = slot[i];
    const Slot& B = slot[j];
    if (B.triangle >= 0)
      for (int k = A.node_begin; k < A.node_begin + A.nodes; ++k) try_node(sn[k], B);
    if (A.triangle >= 0)
      for (int k = B.node_begin; k < B.node_begin + B.nodes; ++k) try_node(sn[k], A);
    for (int k = A.edge_begin; k < A.edge_begin + A.edges; ++k)
      for (int m = B.edge_begin; m < B.edge_begin + B.edges; ++m) try_edges(se[k], se[m]);
  });
  sort_candidates(pt_candidates_, pt_sorted_, triangles_.size(), [](const PtCandidate& c) { return c.triangle; },
                  [](const PtCandidate& c) { return c.node; });
  sort_candidates(ee_candidates_, ee_sorted_, edges_.size(), [](const EeCandidate& c) { return c.first; },
                  [](const EeCandidate& c) { return c.second; });
}

// The tree's items in its leaf order, each with what the pair tests read: the triangle's box
// inflated by r and nodes, the owned nodes' positions, the owned edges' boxes (compute_boxes'
// values, so the tests are those of brute force to the bit).
void ContactModel::gather_slots(const double* x) {
  const std::vector<int>& order = tree_.order();
  const int num_tri = static_cast<int>(triangles_.size());
  slots_.resize(order.size());
  slot_nodes_.clear();
  slot_edges_.clear();
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int item = order[k];
    Slot& s = slots_[k];
    s.node_begin = static_cast<int>(slot_nodes_.size());
    s.edge_begin = static_cast<int>(slot_edges_.size());
    if (item >= num_tri) {  // a loose node: no triangle, owns itself
      const int a = loose_nodes_[item - num_tri];
      s.triangle = -1;
      s.nodes = 1, s.edges = 0;
      slot_nodes_.push_back({{x[3 * a], x[3 * a + 1], x[3 * a + 2]}, a});
      continue;
    }
    const Owned& o = owned_[item];
    s.triangle = item;
    s.box = tri_boxes_[item];
    for (int m = 0; m < 3; ++m) s.nodes_of[m] = triangles_[item][m];
    s.nodes = o.nodes, s.edges = o.edges;
    for (int m = 0; m < o.nodes; ++m) {
      const int a = o.node[m];
      slot_nodes_.push_back({{x[3 * a], x[3 * a + 1], x[3 * a + 2]}, a});
    }
    for (int m = 0; m < o.edges; ++m) {
      const int e = o.edge[m];
      slot_edges_.push_back({edge_boxes_[e], e, {edges_[e][0], edges_[e][1]}});
    }
  }
}

void ContactModel::broad_phase_brute(const double* x, double r) {
  compute_boxes(x, r);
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
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e)
    for (int g = e + 1; g < static_cast<int>(edges_.size()); ++g)
      if (overlap(edge_boxes_[g], edge_boxes_[e]) && !excluded_edge_edge(e, g))
        ee_candidates_.push_back({e, g, {edges_[e][0], edges_[e][1]}, {edges_[g][0], edges_[g][1]}});
}

// Keeps the box candidates whose closest-point distance at x is < r and derives the node-edge
// and node-node terms: every edge / node (not containing A) within r of node A belongs to a
// triangle not containing A within r of A (its distance is <= theirs), so they are the sides and
// corners of A's stored triangles with a nonzero weight, deduplicated per node.
void ContactModel::candidate_distances(const double* x, double r) {
  constexpr double beyond = std::numeric_limits<double>::infinity();
  pt_distance_.resize(pt_candidates_.size());
  PointTriangleProximity pt;
  for (std::size_t i = 0; i < pt_candidates_.size(); ++i) {
    const PtCandidate& c = pt_candidates_[i];
    pt_distance_[i] = point_triangle_proximity(x + 3 * c.node, x + 3 * c.tri[0], x + 3 * c.tri[1], x + 3 * c.tri[2], r, pt)
                          ? pt.distance
                          : beyond;
  }
  ee_distance_.resize(ee_candidates_.size());
  for (std::size_t i = 0; i < ee_candidates_.size(); ++i) {
    const EeCandidate& c = ee_candidates_[i];
    ee_distance_[i] = segment_segment_distance(x + 3 * c.p[0], x + 3 * c.p[1], x + 3 * c.q[0], x + 3 * c.q[1]);
  }
}

// Adaptive skin (ContactParams::adaptive_skin, contact/README.md §5). The box candidates were
// collected with the skin `built`; their distances give, for every smaller skin s, the terms a
// list of skin s would store, n(s). A list of skin s lasts N(s) = max(1, s / (2 u)) calls at the
// last interval's drift u = max|x - X| / calls, so the cost per call is modelled as
//   f(s) = C_rebuild / N(s) + n(s),   C_rebuild = R (#triangles + #edges) + #box candidates,
// in units of one stored term evaluated by the narrow phase. R = 60: on the main job
// (scenes/one_fold_tube.json) a rebuild cost 1.85 ms for 1088 triangles and 1650 edges, a
// stored term ~11 ns per call (perf). The skins tried are s_min 2^(k/4) up to `built`.
// Deterministic: from the positions alone.
double ContactModel::choose_skin(double built) {
  const double h = params_.thickness, s_min = std::min(0.5 * h, built);
  skin_bins_.clear();
  for (double s = s_min; s < built; s *= 1.189207115002721) skin_bins_.push_back(s);  // 2^(1/4)
  skin_bins_.push_back(built);
  const std::size_t k = skin_bins_.size();
  skin_counts_.assign(k, 0);
  auto count = [&](double d) {  // into the first bin whose list would store it (d < h + s)
    const auto it = std::upper_bound(skin_bins_.begin(), skin_bins_.end(), d - h);
    if (it != skin_bins_.end()) ++skin_counts_[static_cast<std::size_t>(it - skin_bins_.begin())];
  };
  for (double d : pt_distance_) count(d);
  for (double d : ee_distance_) count(d);
  const double rebuild = 60.0 * static_cast<double>(triangles_.size() + edges_.size()) +
                         static_cast<double>(pt_candidates_.size() + ee_candidates_.size());
  double best = built, best_cost = std::numeric_limits<double>::infinity(), stored = 0;
  for (std::size_t i = 0; i < k; ++i) {
    stored += static_cast<double>(skin_counts_[i]);
    const double calls = drift_per_call_ > 0 ? std::max(1.0, skin_bins_[i] / (2 * drift_per_call_))
                                             : std::numeric_limits<double>::infinity();
    const double cost = rebuild / calls + stored;
    if (cost < best_cost) best_cost = cost, best = skin_bins_[i];
  }
  return best;
}

void ContactModel::exact_filter(const double* x, double r) {
  if (pt_distance_.size() != pt_candidates_.size() || ee_distance_.size() != ee_candidates_.size())
    candidate_distances(x, r);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < pt_candidates_.size(); ++i)
    if (pt_distance_[i] < r) pt_candidates_[kept++] = pt_candidates_[i];
  pt_candidates_.resize(kept);
  kept = 0;
  for (std::size_t i = 0; i < ee_candidates_.size(); ++i)
    if (ee_distance_[i] < r) ee_candidates_[kept++] = ee_candidates_[i];
  ee_candidates_.resize(kept);
  pt_distance_.clear();
  ee_distance_.clear();
  // group the stored point-triangle candidates by node (counting sort)
  by_node_start_.assign(num_nodes_ + 1, 0);
  for (const PtCandidate& c : pt_candidates_) ++by_node_start_[c.node + 1];
  for (int a = 0; a < num_nodes_; ++a) by_node_start_[a + 1] += by_node_start_[a];
  by_node_.resize(pt_candidates_.size());
  scratch_.assign(by_node_start_.begin(), by_node_start_.end() - 1);
  for (int i = 0; i < static_cast<int>(pt_candidates_.size()); ++i) by_node_[scratch_[pt_candidates_[i].node]++] = i;
  const double r2 = r * r;
  auto dist2_point_segment = [](const double* a, const double* p0, const double* p1) {
    double d[3], q[3];
    for (int m = 0; m < 3; ++m) d[m] = p1[m] - p0[m], q[m] = a[m] - p0[m];
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], qd = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
    const double t = qd <= 0 ? 0.0 : qd >= dd ? 1.0 : qd / dd;
    for (int m = 0; m < 3; ++m) q[m] -= t * d[m];
    return q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
  };
  for (int a = 0; a < num_nodes_; ++a) {
    const int b0 = by_node_start_[a], b1 = by_node_start_[a + 1];
    if (b0 == b1) continue;
    const double* xa = x + 3 * a;
    scratch_.clear();
    for (int i = b0; i < b1; ++i)
      for (int e : tri_edges_[pt_candidates_[by_node_[i]].triangle])
        if (edge_weight_[e] != 0) scratch_.push_back(e);
    std::sort(scratch_.begin(), scratch_.end());
    scratch_.erase(std::unique(scratch_.begin(), scratch_.end()), scratch_.end());
    for (int e : scratch_) {
      const int p0 = edges_[e][0], p1 = edges_[e][1];
      if (dist2_point_segment(xa, x + 3 * p0, x + 3 * p1) < r2) pe_candidates_.push_back({a, e, {p0, p1}, edge_weight_[e]});
    }
    scratch_.clear();
    for (int i = b0; i < b1; ++i)
      for (int v : pt_candidates_[by_node_[i]].tri)
        if (vertex_weight_[v] != 0) scratch_.push_back(v);
    std::sort(scratch_.begin(), scratch_.end());
    scratch_.erase(std::unique(scratch_.begin(), scratch_.end()), scratch_.end());
    for (int v : scratch_) {
      const double* xv = x + 3 * v;
      const double d2 = (xa[0] - xv[0]) * (xa[0] - xv[0]) + (xa[1] - xv[1]) * (xa[1] - xv[1]) + (xa[2] - xv[2]) * (xa[2] - xv[2]);
      if (d2 < r2) pp_candidates_.push_back({a, v, vertex_weight_[v]});
    }
  }
  collect_crease_edges();
}

// The edges of the stored edge-edge terms, and their triangles: the only crease weights (and
// normals) the narrow phase reads, so the only ones it computes per call. Derived from the
// stored list (after each rebuild and after a checkpoint's list is loaded).
void ContactModel::collect_crease_edges() {
  edge_mark_.assign(edges_.size(), 0);
  tri_mark_.assign(triangles_.size(), 0);
  crease_edges_.clear();
  crease_tris_.clear();
  for (const EeCandidate& c : ee_candidates_)
    for (int e : {c.first, c.second}) {
      if (edge_mark_[e]) continue;
      edge_mark_[e] = 1;
      crease_edges_.push_back(e);
      for (int t : edge_tris_[e])
        if (t >= 0 && !tri_mark_[t]) tri_mark_[t] = 1, crease_tris_.push_back(t);
    }
}

void ContactModel::rebuild_candidates(const double* x, double inflation, double* adaptive_skin, double slack) {
  pt_candidates_.clear();
  ee_candidates_.clear();
  pe_candidates_.clear();
  pp_candidates_.clear();
  pt_distance_.clear();
  ee_distance_.clear();
  if (params_.broad_phase == BroadPhase::brute_force)
    broad_phase_brute(x, inflation);
  else
    broad_phase_tree(x, inflation);
  stats_.box_point_triangle_candidates = pt_candidates_.size();
  stats_.box_edge_edge_candidates = ee_candidates_.size();
  if (adaptive_skin != nullptr) {  // choose the skin, keep the terms within h* + it
    candidate_distances(x, inflation);
    *adaptive_skin = choose_skin(*adaptive_skin);
    inflation = params_.thickness + *adaptive_skin + slack;
  }
  exact_filter(x, inflation);
  ++rebuilds_;
  stats_.broad_phase_rebuilt = true;
}

// max over nodes of |x - x_rebuild| (Euclidean; NaN positions give NaN)
double ContactModel::displacement_since_rebuild(const double* x) const {
  const double* x0 = x_rebuild_.data();
  const std::size_t n = x_rebuild_.size() / 3;
  double d2 = 0;
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = x[3 * i] - x0[3 * i], b = x[3 * i + 1] - x0[3 * i + 1], c = x[3 * i + 2] - x0[3 * i + 2];
    const double di = a * a + b * b + c * c;
    d2 = di > d2 ? di : d2;
    finite &= di == di;
  }
  return finite ? std::sqrt(d2) : std::numeric_limits<double>::quiet_NaN();
}

// omega_e = smoothstep((cos(theta_c/2) - c) / (cos(theta_c/2) - cos theta_c)), c = sgn n1.n2 the
// cosine of the dihedral angle (ContactParams::crease_angle; omega = 0 below theta_c/2, 1 above
// theta_c), n1, n2 the unit normals of the edge's two triangles (tri_normal_ of this call),
// sgn = edge_sign_. d(n1.n2)/dN1 = (n2 - (n1.n2) n1)/|N1| with N1 = (b - a) x (c - a) of
// triangle (a, b, c), and d(g.N)/da = g x (c - b), d/db = (c - a) x g, d/dc = g x (b - a).
double ContactModel::crease_weight(const double* x, int e, double (*grad)[3]) const {
  const auto& ft = edge_tris_[e];
  if (grad != nullptr)
    for (int r = 0; r < 6; ++r) grad[r][0] = grad[r][1] = grad[r][2] = 0;
  if (params_.crease_angle <= 0 || ft[1] < 0) return 1.0;
  const double* n1 = &tri_normal_[3 * ft[0]];
  const double* n2 = &tri_normal_[3 * ft[1]];
  const double c12 = n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2];
  double ds;
  const double w = kernels_detail::smoothstep((crease_cos_lo_ - edge_sign_[e] * c12) * crease_inv_width_, ds);
  if (grad == nullptr || ds == 0) return w;
  const double dw_dc = -ds * crease_inv_width_ * edge_sign_[e];  // d omega / d(n1.n2)
  for (int side = 0; side < 2; ++side) {
    const int t = ft[side];
    const double* na = side == 0 ? n1 : n2;
    const double* nb = side == 0 ? n2 : n1;
    double g[3];
    for (int m = 0; m < 3; ++m) g[m] = dw_dc * (nb[m] - c12 * na[m]) * tri_inv_area2_[t];
    const double* a = x + 3 * triangles_[t][0];
    const double* b = x + 3 * triangles_[t][1];
    const double* c = x + 3 * triangles_[t][2];
    double cb[3], ca[3], ba[3];
    kernels_detail::sub(c, b, cb);
    kernels_detail::sub(c, a, ca);
    kernels_detail::sub(b, a, ba);
    kernels_detail::cross(g, cb, grad[3 * side]);
    kernels_detail::cross(ca, g, grad[3 * side + 1]);
    kernels_detail::cross(g, ba, grad[3 * side + 2]);
  }
  return w;
}

// Narrow phase over the stored terms: every term whose closest-point distance at x is < h*
// (contact/README.md §1). Term j acts with weight c_j (point-triangle 1, node-edge c_e, node-node
// c_v, edge-edge its mollifier M(x)): energy c_j U(d_j), force c_j alpha_i (F n + f_T) on node
// i, plus -U(d_j) dM/dx_i for edge-edge.
void ContactModel::narrow_phase(const double* x, const double* v, double* f) {
  const double h = params_.thickness, k = params_.stiffness, zeta = params_.damping_ratio;
  const double mu = params_.friction, v_eps = params_.friction_velocity;
  PairInput in;
  PairForce out;
  int nodes[4];
  auto apply = [&](int count, double distance, double weight, const double (*grad_weight)[3]) {
    for (int i = 0; i < 4; ++i) {
      in.v[i] = v != nullptr ? v + 3 * nodes[i] : nullptr;
      in.inv_mass[i] = inv_mass_.empty() ? 0.0 : inv_mass_[nodes[i]];
    }
    in.overlap = h - distance;
    pair_force(in, k, zeta, mu, v_eps, out);
    for (int i = 0; i < count; ++i)
      for (int m = 0; m < 3; ++m) f[3 * nodes[i] + m] += weight * out.force[i][m];
    if (grad_weight != nullptr)
      for (int i = 0; i < 4; ++i)
        for (int m = 0; m < 3; ++m) f[3 * nodes[i] + m] -= out.energy * grad_weight[i][m];
    stats_.penalty_energy += weight * out.energy;
    stats_.dissipated_power += weight * out.dissipated_power;
    stats_.friction_power += weight * out.friction_power;
    if (weight > 0) {
      stats_.max_penetration = std::max(stats_.max_penetration, in.overlap / h);
      stats_.max_normal_force = std::max(stats_.max_normal_force, weight * out.normal_force);
    }
  };

  PointTriangleProximity pt;
  for (const PtCandidate& c : pt_candidates_) {
    if (!point_triangle_proximity(x + 3 * c.node, x + 3 * c.tri[0], x + 3 * c.tri[1], x + 3 * c.tri[2], h, pt)) continue;
    nodes[0] = c.node, nodes[1] = c.tri[0], nodes[2] = c.tri[1], nodes[3] = c.tri[2];
    in.alpha[0] = 1, in.alpha[1] = -pt.w[0], in.alpha[2] = -pt.w[1], in.alpha[3] = -pt.w[2];
    for (int m = 0; m < 3; ++m) in.normal[m] = pt.normal[m];
    apply(4, pt.distance, 1.0, nullptr);
    ++stats_.point_triangle_pairs;
    active_.push_back({PairKind::point_triangle, c.node, c.triangle, pt.distance, out.normal_force, 1.0});
  }
  PointEdgeProximity pe;
  for (const PeCandidate& c : pe_candidates_) {
    if (!point_edge_proximity(x + 3 * c.node, x + 3 * c.p[0], x + 3 * c.p[1], h, pe)) continue;
    nodes[0] = c.node, nodes[1] = c.p[0], nodes[2] = c.p[1], nodes[3] = c.node;
    in.alpha[0] = 1, in.alpha[1] = -pe.w[0], in.alpha[2] = -pe.w[1], in.alpha[3] = 0;
    for (int m = 0; m < 3; ++m) in.normal[m] = pe.normal[m];
    apply(3, pe.distance, c.weight, nullptr);
    ++stats_.point_edge_pairs;
    active_.push_back({PairKind::point_edge, c.node, c.edge, pe.distance, out.normal_force, c.weight});
  }
  for (const PpCandidate& c : pp_candidates_) {
    if (!point_point_proximity(x + 3 * c.node, x + 3 * c.vertex, h, pe)) continue;
    nodes[0] = c.node, nodes[1] = c.vertex, nodes[2] = c.node, nodes[3] = c.node;
    in.alpha[0] = 1, in.alpha[1] = -1, in.alpha[2] = 0, in.alpha[3] = 0;
    for (int m = 0; m < 3; ++m) in.normal[m] = pe.normal[m];
    apply(2, pe.distance, c.weight, nullptr);
    ++stats_.point_point_pairs;
    active_.push_back({PairKind::point_point, c.node, c.vertex, pe.distance, out.normal_force, c.weight});
  }
  // edge-edge: crease weight W = 1 - (1 - omega_e)(1 - omega_g) (cheap rejection of flat-flat
  // pairs first), energy W M U
  if (!ee_candidates_.empty() && params_.crease_angle > 0) {
    crease_cos_lo_ = std::cos(0.5 * params_.crease_angle);
    crease_inv_width_ = 1.0 / (crease_cos_lo_ - std::cos(params_.crease_angle));
    tri_normal_.resize(3 * triangles_.size());
    tri_inv_area2_.resize(triangles_.size());
    for (const int t : crease_tris_) {
      double e1[3], e2[3], n[3];
      kernels_detail::sub(x + 3 * triangles_[t][1], x + 3 * triangles_[t][0], e1);
      kernels_detail::sub(x + 3 * triangles_[t][2], x + 3 * triangles_[t][0], e2);
      kernels_detail::cross(e1, e2, n);
      const double inv = 1.0 / std::sqrt(kernels_detail::dot(n, n));
      tri_inv_area2_[t] = inv;
      for (int m = 0; m < 3; ++m) tri_normal_[3 * t + m] = n[m] * inv;
    }
    edge_omega_.resize(edges_.size());
    for (const int e : crease_edges_) edge_omega_[e] = crease_weight(x, e, nullptr);
  } else {
    edge_omega_.assign(edges_.size(), 1.0);
  }
  EdgeEdgeProximity ee;
  double grad_w[4][3], grad_e[6][3], grad_g[6][3];
  for (const EeCandidate& c : ee_candidates_) {
    const double we = edge_omega_[c.first], wg = edge_omega_[c.second];
    const double W = 1 - (1 - we) * (1 - wg);
    if (!(W > 0)) continue;
    if (!edge_edge_proximity(x + 3 * c.p[0], x + 3 * c.p[1], x + 3 * c.q[0], x + 3 * c.q[1], h, ee)) continue;
    nodes[0] = c.p[0], nodes[1] = c.p[1], nodes[2] = c.q[0], nodes[3] = c.q[1];
    in.alpha[0] = 1 - ee.s, in.alpha[1] = ee.s, in.alpha[2] = -(1 - ee.t), in.alpha[3] = -ee.t;
    for (int m = 0; m < 3; ++m) in.normal[m] = ee.normal[m];
    for (int i = 0; i < 4; ++i)
      for (int m = 0; m < 3; ++m) grad_w[i][m] = W * ee.grad_mollifier[i][m];
    apply(4, ee.distance, W * ee.mollifier, grad_w);
    if (W < 1) {  // - U M grad W on the nodes of the edges' triangles
      const double scale = out.energy * ee.mollifier;
      const int edge[2] = {c.first, c.second};
      const double other[2] = {1 - wg, 1 - we};
      for (int side = 0; side < 2; ++side) {
        double (*g)[3] = side == 0 ? grad_e : grad_g;
        const double wi = crease_weight(x, edge[side], g);
        if (!(wi > 0 && wi < 1)) continue;
        const auto& ft = edge_tris_[edge[side]];
        for (int r = 0; r < 6; ++r) {
          const int node = triangles_[ft[r / 3]][r % 3];
          for (int m = 0; m < 3; ++m) f[3 * node + m] -= scale * other[side] * g[r][m];
        }
      }
    }
    ++stats_.edge_edge_pairs;
    active_.push_back({PairKind::edge_edge, c.first, c.second, ee.distance, out.normal_force, W * ee.mollifier});
  }
  stats_.point_triangle_candidates = pt_candidates_.size();
  stats_.edge_edge_candidates = ee_candidates_.size();
  stats_.point_edge_candidates = pe_candidates_.size();
  stats_.point_point_candidates = pp_candidates_.size();
}

void ContactModel::add_forces(const double* x, const double* v, double* f) {
  const double h = params_.thickness, s = params_.skin, zeta = params_.damping_ratio;
  if (v != nullptr && zeta > 0 && inv_mass_.empty())
    throw std::logic_error("ContactModel::add_forces: damping_ratio > 0 needs nodal masses (call set_masses)");
  const ContactStats zero;
  stats_ = zero;
  active_.clear();
  const auto t0 = clock_type::now();
  if (s == 0) {
    // rebuild every call with boxes inflated by h*: the list is exactly the candidate set
    rebuild_candidates(x, h);
    candidates_valid_ = false;
  } else {
    // Verlet list. Exactness (no active term at x is missing from the stored list): let X be
    // the positions of the last rebuild and D = max_i |x_i - X_i| <= s/2 (Euclidean; else we
    // rebuild now). Every closest-point distance used here (point-triangle, point-edge,
    // point-point, segment-segment) is the minimum over fixed barycentric combinations of the
    // nodes, each of which moves by at most D, so it changes by at most 2D <= s. A term active
    // at x (distance < h*) therefore had distance < h* + s at X and was stored (the rebuild
    // keeps exactly the non-excluded terms with distance < h* + s + slack at X; its box broad
    // phase is inflated by the same amount). Edge-edge terms are active only where their
    // closest points are interior to both edges, i.e. at the segment-segment distance. The
    // narrow phase evaluates every stored term at x, so the active terms are exactly those of a
    // rebuild at x, in another order. slack = 16 eps (max|X| + h* + s) covers the rounding of the
    // distances and of |x - X|. NaN positions force a rebuild (which throws).
    // With the adaptive skin the list's own skin skin_ (<= s) takes the place of s above.
    bool rebuild = !candidates_valid_ || x_rebuild_.size() != static_cast<std::size_t>(3 * num_nodes_);
    if (!rebuild) {
      stats_.max_displacement = displacement_since_rebuild(x);
      rebuild = !(stats_.max_displacement <= 0.5 * skin_);
    }
    if (rebuild) {
      double xmax = 0;
      for (int i = 0; i < 3 * num_nodes_; ++i) xmax = std::max(xmax, std::abs(x[i]));
      const double slack = 16 * DBL_EPSILON * (xmax + h + s);
      if (params_.adaptive_skin) {
        // the drift of the interval that ends here; the boxes are built with up to twice the
        // list's last skin (the first time with s), and the skin chosen among the smaller ones
        const bool had_list = candidates_valid_ && calls_since_rebuild_ > 0;
        if (had_list) drift_per_call_ = stats_.max_displacement / static_cast<double>(calls_since_rebuild_);
        double built = had_list ? std::min(s, std::max(0.5 * h, 2 * skin_)) : s;
        rebuild_candidates(x, h + built + slack, &built, slack);
        skin_ = built;
      } else {
        rebuild_candidates(x, h + s + slack);
        skin_ = s;
      }
      x_rebuild_.assign(x, x + 3 * num_nodes_);
      candidates_valid_ = true;
      calls_since_rebuild_ = 0;
    }
    ++calls_since_rebuild_;
    stats_.list_skin = skin_;
  }
  stats_.stored_point_triangle_candidates = pt_candidates_.size();
  stats_.stored_edge_edge_candidates = ee_candidates_.size();
  const auto t1 = clock_type::now();
  stats_.broad_phase_seconds = std::chrono::duration<double>(t1 - t0).count();
  narrow_phase(x, v, f);
  stats_.narrow_phase_seconds = seconds_since(t1);
}

// The one member list of save_state and load_state (archive/binary.hpp).
template <class A>
void ContactModel::state(A& a) {
  a.section("contact");
  a.key("point_triangle_candidates").io(pt_candidates_).key("edge_edge_candidates").io(ee_candidates_);
  a.key("point_edge_candidates").io(pe_candidates_).key("point_point_candidates").io(pp_candidates_);
  a.key("x_rebuild").io(x_rebuild_);
  a.key("list").io(candidates_valid_).io(skin_).io(calls_since_rebuild_).io(drift_per_call_).io(rebuilds_);
  a.section("contact_filter");
  a.key("scalars").io(filter_separation_).io(scan_).io(scan_first_).io(lower_list_);
  a.key("changed_scan").io(changed_scan_).key("pt_flag_scan").io(pt_flag_scan_).key("ee_flag_scan").io(ee_flag_scan_);
  a.key("zone_parent").io(zone_parent_).key("zone_contraction").io(zone_contraction_).key("frozen").io(frozen_);
  a.key("pt_lower").io(pt_lower_).key("ee_lower").io(ee_lower_);
  a.key("x_last_filter").io(x_last_filter_).key("moved").io(moved_);
}

void ContactModel::save_state(archive::Writer& w) const { const_cast<ContactModel*>(this)->state(w); }

// Loaded, every index and size is checked against this mesh: the next call indexes with them.
void ContactModel::load_state(archive::Reader& r) {
  state(r);
  const int n = num_nodes_, nt = static_cast<int>(triangles_.size()), ne = static_cast<int>(edges_.size());
  auto node_ok = [n](int i) { return i >= 0 && i < n; };
  for (const PtCandidate& c : pt_candidates_)
    if (!node_ok(c.node) || c.triangle < 0 || c.triangle >= nt || !node_ok(c.tri[0]) || !node_ok(c.tri[1]) || !node_ok(c.tri[2]))
      r.fail("a point-triangle candidate outside the mesh");
  for (const EeCandidate& c : ee_candidates_)
    if (c.first < 0 || c.second >= ne || c.first >= c.second || !node_ok(c.p[0]) || !node_ok(c.p[1]) || !node_ok(c.q[0]) || !node_ok(c.q[1]))
      r.fail("an edge-edge candidate outside the mesh");
  for (const PeCandidate& c : pe_candidates_)
    if (!node_ok(c.node) || c.edge < 0 || c.edge >= ne || !node_ok(c.p[0]) || !node_ok(c.p[1]))
      r.fail("a point-edge candidate outside the mesh");
  for (const PpCandidate& c : pp_candidates_)
    if (!node_ok(c.node) || !node_ok(c.vertex)) r.fail("a point-point candidate outside the mesh");
  // Sized as the filter sizes them (per node; per stored candidate while the bounds belong to
  // this list), or empty before its first call.
  auto sized = [&r](std::size_t got, std::size_t want, const char* what) {
    if (got != 0 && got != want) r.fail(std::string(what) + ": " + std::to_string(got) + " entries where " + std::to_string(want) + " are needed");
  };
  const std::size_t nn = static_cast<std::size_t>(n), npt = pt_candidates_.size(), nee = ee_candidates_.size();
  sized(x_rebuild_.size(), 3 * nn, "x_rebuild");
  sized(x_last_filter_.size(), 3 * nn, "x_last_filter");
  sized(changed_scan_.size(), nn, "changed_scan");
  sized(zone_parent_.size(), nn, "zone_parent");
  sized(zone_contraction_.size(), nn, "zone_contraction");
  sized(frozen_.size(), nn, "frozen");
  sized(moved_.size(), nn, "moved");
  if (lower_list_ == rebuilds_) {
    sized(pt_flag_scan_.size(), npt, "pt_flag_scan");
    sized(pt_lower_.size(), npt, "pt_lower");
    sized(ee_flag_scan_.size(), nee, "ee_flag_scan");
    sized(ee_lower_.size(), nee, "ee_lower");
  }
  for (int p : zone_parent_)
    if (p < -1 || p >= n) r.fail("a zone parent outside the mesh");
  collect_crease_edges();  // of the loaded list, its indices checked above
}

}  // namespace contact
