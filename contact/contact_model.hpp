#pragma once
// Self-contact of a triangle membrane (physics.md §2, Provot 1997 / Bridson-Fedkiw-Anderson
// 2002): penalty repulsion with damping and optional Coulomb friction between
//   - point-triangle pairs (node A, triangle IJK not containing A, projection inside), and
//   - edge-edge pairs (two edges sharing no node, closest points interior to both),
// closer than the contact thickness h*. Energy 0.5 k_p delta^2 per active pair; its force is
// exactly minus the gradient of that energy (contact/README.md §1), forces conserve linear and
// angular momentum (friction: linear only). Solver-agnostic: positions, velocities and forces
// are flat arrays of #nodes*3 values (node i at [3i], [3i+1], [3i+2]), so springmass and the
// deal.II reference can both call it.
//
// Precompute/evaluate split: the constructor takes the connectivity (mesh.triangles and the
// node count; positions come with every call), builds the unique edge list and, for
// exclude_rings > 0, the ring neighbourhoods. With skin = 0 (default) add_forces() rebuilds the
// broad phase from the given positions every call; with skin > 0 it keeps a Verlet candidate
// list built with boxes inflated by h* + skin and rebuilds it only when some node has moved by
// more than skin/2 (along some axis) since the last rebuild, with identical results
// (contact/README.md §5). It allocates nothing once its buffers have grown to the size the
// configuration needs.

#include "contact/kernels.hpp"
#include "contact/params.hpp"
#include "contact/spatial_hash.hpp"
#include "geometry/mesh.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace contact {

enum class PairKind { point_triangle, edge_edge };

// One active pair of the last add_forces() call.
struct ActivePair {
  PairKind kind;
  int first;      // point_triangle: node A; edge_edge: the smaller edge index
  int second;     // point_triangle: triangle index; edge_edge: the larger edge index
  double distance;      // |d| [m], < h*
  double normal_force;  // F >= 0 [N] (damping included)
};

// Figures of the last add_forces() call.
struct ContactStats {
  int point_triangle_pairs = 0;  // active pairs
  int edge_edge_pairs = 0;
  double penalty_energy = 0;    // sum 0.5 k_p delta^2 over active pairs [J]
  double dissipated_power = 0;  // damping + friction power removed [W], >= 0
  double friction_power = 0;    // the friction part of dissipated_power [W]
  double max_penetration = 0;   // max (h* - |d|) / h* over active pairs [-] (0 if none)
  double max_normal_force = 0;  // largest F of a pair [N]
  // Broad-phase candidates = pairs sent to the narrow phase (boxes overlap, no shared node /
  // outside the excluded rings).
  std::size_t point_triangle_candidates = 0;
  std::size_t edge_edge_candidates = 0;
  double cell_size = 0;             // hash cell edge [m] of the last rebuild (0 for brute force)
  double broad_phase_seconds = 0;   // displacement check, boxes, hash build and queries [s]
  double narrow_phase_seconds = 0;  // box filter of stored candidates, proximity tests, forces [s]
  // Verlet list (skin > 0; with skin = 0 every call rebuilds and the stored list is the
  // candidate list above).
  bool broad_phase_rebuilt = false;  // this call rebuilt the candidate list
  double max_displacement = 0;       // max over nodes and axes of |x - x_rebuild| [m] (before a rebuild)
  std::size_t stored_point_triangle_candidates = 0;  // pairs in the stored list (boxes + skin)
  std::size_t stored_edge_edge_candidates = 0;
  // the last rebuild indexed the nodes in the spatial hash (bounding box too sparse for the
  // dense grid) instead of the uniform grid
  bool used_hash_fallback = false;
  int active_pairs() const { return point_triangle_pairs + edge_edge_pairs; }
};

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

  // Forces a rebuild of the candidate list at the next add_forces() call (needed only if the
  // caller wants a rebuild for its own reasons; the skin criterion is checked every call).
  void invalidate_candidates() { candidates_valid_ = false; }
  // Number of broad-phase rebuilds so far (= number of add_forces() calls when skin = 0).
  long broad_phase_rebuilds() const { return rebuilds_; }

  const ContactStats& stats() const { return stats_; }
  const std::vector<ActivePair>& active_pairs() const { return active_; }
  const std::vector<std::array<int, 2>>& edges() const { return edges_; }  // unique, i < j
  int num_nodes() const { return num_nodes_; }

 private:
  struct PtCandidate {
    int node, triangle;
    int tri[3];  // the triangle's nodes (saves an indirection in the narrow phase)
  };
  struct EeCandidate {
    int first, second;  // edge indices, first < second
    int p[2], q[2];     // their nodes
  };
  template <bool Filter>
  void narrow_phase(const double* x, const double* v, double* f);
  void rebuild_candidates(const double* x, double inflation);
  void broad_phase_hash(const double* x, double inflation);
  void broad_phase_brute(const double* x, double inflation);
  void compute_boxes(const double* x, double inflation);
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

  // per-call buffers (capacity reused)
  std::vector<Box> tri_boxes_, edge_boxes_;
  std::vector<double> edge_mid_;  // #edges*3 edge midpoints [m]
  double edge_half_extent_[3] = {0, 0, 0};  // largest half extent of an edge box per axis [m]
  UniformGrid node_grid_, edge_grid_;
  SpatialHash node_hash_, edge_hash_;  // fallback for sparse configurations
  std::vector<PtCandidate> pt_candidates_;
  std::vector<EeCandidate> ee_candidates_;
  // Verlet list state (skin > 0)
  std::vector<double> x_rebuild_;  // positions at the last rebuild
  bool candidates_valid_ = false;
  long rebuilds_ = 0;
  std::vector<ActivePair> active_;
  ContactStats stats_;
};

}  // namespace contact
