#pragma once
// Self-contact of a triangle membrane (papers/physics.md §2, Provot 1997 / Bridson-Fedkiw-Anderson
// 2002): penalty repulsion with damping and optional Coulomb friction. The energy is a continuous
// (C^1) function of the positions (contact/README.md §1):
//   - node-surface: for each node A, sum over triangles, edges and nodes sigma not containing A
//     of c_sigma U(d(A, sigma)), d the closest-point distance, c the inclusion-exclusion weights
//     (1, 1 - #triangles of the edge, ...), U(d) = 0.5 k_p (h* - d)^2 for d < h*: exactly U of
//     the distance to a locally flat sheet, wherever the closest point lies;
//   - edge-edge: two edges sharing no node, closest points of the lines interior to both,
//     energy W M U(d) with a mollifier M (0 at the segment ends and for parallel edges) and a
//     crease weight W (0 between two locally flat sheets).
// Forces are exactly minus the gradient of that energy and conserve linear and angular
// momentum (friction: linear only). Solver-agnostic: positions, velocities and forces are flat
// arrays of #nodes*3 values (node i at [3i], [3i+1], [3i+2]), so springmass and the deal.II
// reference can both call it.
//
// Precompute/evaluate split: the constructor takes the connectivity (mesh.triangles and the
// node count; positions come with every call), builds the unique edge list, the weights and,
// for exclude_rings > 0, the ring neighbourhoods. With skin = 0 (default) add_forces() rebuilds
// the term list from the given positions every call; with skin > 0 it keeps a Verlet list of the
// terms closer than h* + skin and rebuilds it only when some node has moved by more than skin/2
// (Euclidean) since the last rebuild, with identical results (contact/README.md §5). It
// allocates nothing once its buffers have grown to the size the configuration needs.

#include "archive/binary.hpp"
#include "contact/box_tree.hpp"
#include "contact/kernels.hpp"
#include "contact/params.hpp"
#include "geometry/mesh.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace contact {

// Terms of the contact energy (contact/README.md §1): node-triangle, edge-edge, and the
// inclusion-exclusion corrections node-edge and node-node (weights c_e, c_v of the mesh).
enum class PairKind { point_triangle, edge_edge, point_edge, point_point };

// One active pair of the last add_forces() call.
struct ActivePair {
  PairKind kind;
  int first;      // node A (edge_edge: the smaller edge index)
  int second;     // triangle / edge / node index (edge_edge: the larger edge index)
  double distance;      // closest-point distance [m], < h*
  double normal_force;  // F >= 0 [N] of the unit term (damping included); the term acts with weight
  double weight;        // 1 (point_triangle), c_e or c_v (integers, may be < 0), M in (0, 1] (edge_edge)
};

// Figures of the last add_forces() call.
struct ContactStats {
  int point_triangle_pairs = 0;  // active terms (distance < h*)
  int edge_edge_pairs = 0;
  int point_edge_pairs = 0;      // inclusion-exclusion corrections (weight c_e != 0)
  int point_point_pairs = 0;     // (weight c_v != 0)
  double penalty_energy = 0;    // sum 0.5 k_p delta^2 over active pairs [J]
  double dissipated_power = 0;  // damping + friction power removed [W], >= 0
  double friction_power = 0;    // the friction part of dissipated_power [W]
  double max_penetration = 0;   // max (h* - |d|) / h* over active pairs [-] (0 if none)
  double max_normal_force = 0;  // largest F of a pair [N]
  // Candidates = terms sent to the narrow phase: the stored list (closest-point distance
  // < h* + skin at the last rebuild, not excluded).
  std::size_t point_triangle_candidates = 0;
  std::size_t edge_edge_candidates = 0;
  std::size_t point_edge_candidates = 0;
  std::size_t point_point_candidates = 0;
  double broad_phase_seconds = 0;   // displacement check, boxes, tree refit and descent [s]
  double narrow_phase_seconds = 0;  // box filter of stored candidates, proximity tests, forces [s]
  // Verlet list (skin > 0; with skin = 0 every call rebuilds and the stored list is the
  // candidate list above).
  bool broad_phase_rebuilt = false;  // this call rebuilt the candidate list
  double max_displacement = 0;       // max over nodes of |x - x_rebuild| (Euclidean) [m] (before a rebuild)
  std::size_t stored_point_triangle_candidates = 0;  // terms in the stored list
  std::size_t stored_edge_edge_candidates = 0;
  std::size_t box_point_triangle_candidates = 0;  // of the last rebuild: box tests passed (before
  std::size_t box_edge_edge_candidates = 0;       // the exact distance filter)
  double list_skin = 0;  // skin of the stored list [m] (ContactParams::skin, or the adaptive choice)
  int active_pairs() const { return point_triangle_pairs + edge_edge_pairs + point_edge_pairs + point_point_pairs; }
};

// Figures of the last filter_velocities() call.
struct FilterStats {
  int flagged_pairs = 0;    // pairs of the first pass that could come within their floor
  int impulses = 0;         // inelastic impulses applied (all passes)
  int passes = 0;           // impulse passes (0: nothing flagged)
  int unresolved_pairs = 0;   // pairs still flagged after the impulse passes (they go to zones)
  int unresolved_receding = 0;  // of them, those whose normal velocity at x_n met its target: flagged
                                // by how the geometry turns over the step, which no impulse along n fixes
  int impact_zones = 0;     // rigid impact zones formed after the impulse passes (Bridson et al. 2002, §7.4)
  int zone_nodes = 0;       // nodes moved rigidly in them
  int zone_rounds = 0;      // rounds of zone growth
  int frozen_nodes = 0;     // nodes stopped by the last-resort fallback (a zone with a held node, or none settled)
  bool candidates_rebuilt = false;  // the step reached beyond the stored candidate list
  double kinetic_change = 0;  // change of 1/2 m v.v of v_{n+1/2} by the filter [J], <= 0
  double seconds = 0;
};

// The velocity filter's floor for a pair at distance d0 [m] with xi = separation h* [m]: xi / 2,
// or d0 / 2 for a pair that starts inside xi / 2 (contact/README.md §7). The impulses hold pairs
// near xi; the band [xi / 2, xi] is the room that lets held layers slide past each other and
// still be certified (a floor at xi itself leaves a pair held there no margin at all).
inline double filter_floor(double d0, double xi) { return d0 >= 0.5 * xi ? 0.5 * xi : 0.5 * d0; }

class ContactModel {
 public:
  // mesh: triangles and node count (positions unused). Throws std::invalid_argument for bad
  // parameters (ContactParams::validate) or a triangle index outside [0, #nodes).
  ContactModel(const geometry::Mesh& mesh, ContactParams params);

  // Nodal masses [kg], #nodes, each > 0 (+infinity for a fixed node); needed if
  // damping_ratio > 0. Throws std::invalid_argument for a wrong size or a non-positive mass.
  void set_masses(const std::vector<double>& nodal_masses);
  // Validated; exclude_rings must not change. Invalidates the candidate list.
  void set_params(const ContactParams& params);
  const ContactParams& params() const { return params_; }

  // f += contact forces at positions x [m] and velocities v [m/s] (#nodes*3 each; v may be
  // null: zero velocity, so no damping and no friction). Updates stats() and active_pairs().
  // Throws std::logic_error if damping_ratio > 0, v is given and set_masses was not called.
  void add_forces(const double* x, const double* v, double* f);

  // Continuous-collision velocity filter (contact/README.md §7): x = x_n, the positions of the
  // last add_forces() call, v = v_{n+1/2} (#nodes*3, changed in place), dt [s]. Afterwards no
  // point-triangle or edge-edge candidate pair (the exclusions of the penalty apply) comes closer
  // than its floor filter_floor(d_n, xi) anywhere on the straight step x_n -> x_n + dt v, d_n its
  // distance at x_n, xi = separation h*: the impulses keep the pairs near xi, the guarantee is
  // xi / 2. Flagged pairs (conservative advancement over the step) receive inelastic normal
  // impulses that keep linear and angular momentum, pairs still flagged move in rigid impact
  // zones, and the nodes of any still flagged are stopped (v = 0: x_{n+1} = x_n, which was clear).
  // Needs set_masses. No-op (returns at once) if params().separation == 0.
  const FilterStats& filter_velocities(const double* x, double* v, double dt);
  const FilterStats& filter_stats() const { return filter_stats_; }
  static constexpr int max_filter_passes = 8;

  // Forces a rebuild of the candidate list at the next add_forces() call (needed only if the
  // caller wants a rebuild for its own reasons; the skin criterion is checked every call).
  void invalidate_candidates() { candidates_valid_ = false; }
  // Number of broad-phase rebuilds so far (= number of add_forces() calls when skin = 0).
  long broad_phase_rebuilds() const { return rebuilds_; }

  const ContactStats& stats() const { return stats_; }
  const std::vector<ActivePair>& active_pairs() const { return active_; }
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }  // unique, i < j
  int num_nodes() const { return num_nodes_; }

  // Checkpoint (apps/checkpoint.hpp), between two steps: everything one call leaves for the
  // next — the stored candidate lists in their order (the order of the force sums), the
  // positions and skin of their rebuild and the adaptive skin's drift, the filter's carried
  // distance bounds and scan stamps, its zones and stopped nodes — so that a resumed run makes
  // the same rebuilds and the same sums. The per-call scratch (tree, boxes, normals) is not: the
  // tree's topology changes the order in which pairs are found, never the sorted lists.
  void save_state(archive::Writer& w) const;
  void load_state(archive::Reader& r);

 private:
  template <class A>
  void state(A& a);
  struct PtCandidate {
    int node, triangle;
    int tri[3];  // the triangle's nodes (saves an indirection in the narrow phase)
  };
  struct EeCandidate {
    int first, second;  // edge indices, first < second
    int p[2], q[2];     // their nodes
  };
  struct PeCandidate {
    int node, edge;
    int p[2];
    double weight;  // c_e
  };
  struct PpCandidate {
    int node, vertex;
    double weight;  // c_v
  };
  void narrow_phase(const double* x, const double* v, double* f);
  void exact_filter(const double* x, double r);
  double choose_skin(double built_skin);
  // Box broad phase at `inflation`, then the exact distance filter. With adaptive_skin: the skin
  // the boxes were built with in, the chosen skin out (the filter then at h* + it + slack).
  void rebuild_candidates(const double* x, double inflation, double* adaptive_skin = nullptr, double slack = 0);
  void candidate_distances(const double* x, double r);
  void broad_phase_tree(const double* x, double inflation);
  void broad_phase_brute(const double* x, double inflation);
  void compute_boxes(const double* x, double inflation);
  template <class C, class Key, class Second>
  void sort_candidates(std::vector<C>& list, std::vector<C>& scratch, std::size_t num_keys, Key key, Second second);
  double displacement_since_rebuild(const double* x) const;
  bool excluded_node_triangle(int a, int t) const;
  bool excluded_edge_edge(int e, int g) const;
  bool within_rings(int a, int b) const;

  ContactParams params_;
  int num_nodes_ = 0;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<double> inv_mass_;  // #nodes, empty until set_masses
  // ring neighbourhoods (CSR, sorted, self included) for exclude_rings > 0
  std::vector<int> ring_start_, ring_nodes_;
  // inclusion-exclusion weights (contact/README.md §1): c_e = 1 - #triangles of edge e,
  // c_v = 1 - #triangles of v - sum_{e at v} c_e; the three edges of each triangle
  std::vector<double> edge_weight_, vertex_weight_;
  std::vector<std::array<int, 3>> tri_edges_;
  // crease weights of the edge-edge terms: the two triangles of each edge and the orientation
  // sign (+1 if they traverse the edge in opposite directions); -1 triangles: boundary or
  // non-manifold edge (omega = 1)
  std::vector<std::array<int, 2>> edge_tris_;
  std::vector<double> edge_sign_;
  std::vector<double> tri_normal_;   // per call: #triangles*3 unit normals
  std::vector<double> tri_inv_area2_;  // per call: 1/|(x_j - x_i) x (x_k - x_i)| [1/m^2]
  std::vector<double> edge_omega_;     // per call: crease weight of the crease edges
  // of the stored list (collect_crease_edges, derived from it): the edges of its edge-edge terms
  // and their triangles, the only ones whose crease weights and normals a call needs
  std::vector<int> crease_edges_, crease_tris_;
  std::vector<char> edge_mark_, tri_mark_;  // scratch of exact_filter
  double crease_cos_lo_ = 1, crease_inv_width_ = 0;
  // omega of edge e at the current normals; grad (if not null) gets d omega/dx for the nodes of
  // the two triangles (6 rows: triangle 0's nodes, then triangle 1's)
  double crease_weight(const double* x, int e, double (*grad)[3]) const;

  // per-call buffers (capacity reused)
  std::vector<Box> tri_boxes_, edge_boxes_;
  std::vector<Box> tree_boxes_;  // triangles, then loose nodes, inflated by half the reach (+ slack)
  BoxTree tree_;                 // of tree_boxes_, refitted at every rebuild
  // broad-phase ownership: the nodes and sides of triangle t of which it is the lowest-numbered
  // triangle
  struct Owned {
    int node[3], edge[3];
    int nodes = 0, edges = 0;
  };
  std::vector<Owned> owned_;
  // The tree's items in its leaf order (gather_slots, every rebuild): what the pair tests read,
  // nearly sequentially.
  struct Slot {
    Box box;              // the triangle's box inflated by r (unset for a loose node)
    int triangle;         // triangle index, -1 for a loose node
    int nodes_of[3];      // the triangle's nodes
    int node_begin, nodes;  // its owned nodes in slot_nodes_
    int edge_begin, edges;  // its owned edges in slot_edges_
  };
  struct SlotNode {
    double p[3];  // position [m]
    int id;
  };
  struct SlotEdge {
    Box box;  // inflated by r/2
    int id;
    int p[2];
  };
  std::vector<Slot> slots_;
  std::vector<SlotNode> slot_nodes_;
  std::vector<SlotEdge> slot_edges_;
  void gather_slots(const double* x);
  void collect_crease_edges();
  std::vector<int> loose_nodes_;  // nodes of no triangle (e.g. cable nodes), in the tree after the triangles
  std::vector<PtCandidate> pt_candidates_;
  std::vector<EeCandidate> ee_candidates_;
  std::vector<PtCandidate> pt_sorted_;  // rebuild scratch of sort_candidates
  std::vector<EeCandidate> ee_sorted_;
  std::vector<int> count_;
  std::vector<PeCandidate> pe_candidates_;
  std::vector<PpCandidate> pp_candidates_;
  std::vector<int> by_node_start_, by_node_;  // rebuild scratch: stored PT candidates grouped by node
  std::vector<int> scratch_;
  // Verlet list state (skin > 0)
  std::vector<double> x_rebuild_;  // positions at the last rebuild
  bool candidates_valid_ = false;
  double skin_ = 0;               // skin of the stored list [m]
  long calls_since_rebuild_ = 0;  // add_forces() calls on the stored list
  double drift_per_call_ = 0;     // max |x - X| / calls at the last rebuild (adaptive skin) [m]
  std::vector<double> skin_bins_;         // adaptive skin: the skins tried [m]
  std::vector<std::size_t> skin_counts_;  // ... and the box candidates each adds
  std::vector<double> pt_distance_, ee_distance_;  // rebuild scratch: distances of the box candidates
  long rebuilds_ = 0;
  std::vector<ActivePair> active_;
  ContactStats stats_;
  // velocity filter (velocity_filter.cpp)
  template <class Visit>
  void for_each_unsafe(const double* x, const double* u, Visit visit);
  double filter_separation_ = 0;        // xi = separation h* [m]
  std::vector<double> step_;            // #nodes*3 dt v (the step) of the filter [m]
  std::vector<double> step_len_;        // #nodes |step| [m]
  std::vector<char> frozen_;            // #nodes
  std::vector<int> zone_parent_;        // #nodes: union-find forest of the impact zones (-1: in none)
  std::vector<int> zone_members_;       // scratch: nodes of the zones, grouped by root
  std::vector<double> zone_contraction_;  // by zone root: cos(theta/2) of its rotation (0: not rigid)
  void move_zones_rigidly(const double* x, double* v, double dt);
  bool settled_by_zone(const int* nodes, double d0);  // the 4 nodes of a candidate pair
  std::vector<double> scratch_velocity_;  // v before the filter (when it acts)
  int scan_ = -1;                         // the filter's scans of the candidates (numbered on over the steps)
  int scan_first_ = 0;                    // the first scan of this step
  std::vector<int> changed_scan_;         // #nodes: the scan during or after which the node's step last changed
  std::vector<int> pt_flag_scan_, ee_flag_scan_;  // per candidate: the last scan that flagged it
  // Distance bounds carried from step to step: a lower bound of each candidate's distance at the
  // last call's positions, lowered by how far its nodes have moved since (moved_), so that a pair
  // far enough apart for this step needs no distance (layers at rest on each other: most pairs).
  std::vector<double> pt_lower_, ee_lower_;  // per candidate [m] (-1: none)
  std::vector<double> x_last_filter_;        // positions of the last call
  std::vector<double> moved_;                // #nodes |x_n - x_last_filter_| [m]
  long lower_list_ = -1;                     // rebuilds_ when the bounds were made (another list: none)
  FilterStats filter_stats_;
};

}  // namespace contact
