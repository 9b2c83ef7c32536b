#pragma once
// Parameters of the self-contact model (papers/physics.md §2) and the helpers that choose them:
// the default penalty stiffness k_p ~ E t A / l^2, the explicit stability bound k_p <= 0.25 m/dt^2
// and its inverse, the damping coefficient c_p = 2 zeta sqrt(k_p m_eff) and the impact
// penetration of a penalty spring. Derivations: contact/README.md.

#include "geometry/mesh.hpp"

#include <vector>

namespace contact {

enum class BroadPhase {
  box_tree,     // bounding-volume tree of the triangles, refitted at each rebuild: cost ~ n + pairs (default)
  brute_force    // all node-triangle and edge-edge pairs: O(n^2), for tests and debugging
};

struct ContactParams {
  // h* [m], > 0: contact thickness, the separation that the penalty maintains. papers/physics.md:
  // h* >= physical thickness and >= v_max dt; keeping the impact penetration below a fraction
  // q of h* at the stability-bound stiffness needs h* >= 2 v dt / q (README.md §4).
  double thickness = 1e-3;
  // k_p [N/m], >= 0: penalty stiffness per active pair (default_stiffness(), stable_stiffness()).
  double stiffness = 1e3;
  // zeta [-], >= 0: damping ratio of each pair, c_p = 2 zeta sqrt(k_p m_eff) (papers/physics.md:
  // 0.5-1). > 0 requires nodal masses (ContactModel::set_masses).
  double damping_ratio = 0.5;
  // mu [-], >= 0: Coulomb friction coefficient (0 = frictionless).
  double friction = 0;
  // v_eps [m/s], > 0: friction regularisation; below it the friction force is viscous,
  // |f_T| = mu F |v_T| / v_eps, above it |f_T| = mu F.
  double friction_velocity = 1e-4;
  // [-], in [0, 0.5]: unused since the point-triangle term uses the closest-point distance
  // (contact/README.md §1); kept so that scenes that set it still load.
  double inside_tolerance = 1e-3;
  // theta_c [rad], in [0, pi): edge-edge terms act where at least one of the two edges is a crease:
  // weight W = 1 - (1 - omega_e)(1 - omega_g), omega of an edge's dihedral angle theta (0 = flat)
  // = 0 for theta <= theta_c/2, 1 for theta >= theta_c, a smoothstep in cos theta between
  // (boundary and non-manifold edges: omega = 1). Between two locally
  // flat sheets the point-triangle terms alone give the exact penalty of the gap, so edge-edge
  // terms there only add stiffness (contact/README.md §1). 0: every edge counts as a crease.
  double crease_angle = 10 * 3.14159265358979323846 / 180;
  // [-], >= 0: pairs whose nodes are within this graph (ring) distance of each other are
  // skipped. 0 skips only pairs that share a node (always skipped); 1 also skips pairs joined
  // by one edge, and so on.
  int exclude_rings = 0;
  BroadPhase broad_phase = BroadPhase::box_tree;
  // s [m], >= 0: Verlet skin of the candidate list (contact/README.md §5). 0 (default): the
  // broad phase is rebuilt every add_forces() call. > 0: candidate pairs are collected with the
  // boxes inflated by h* + s and reused (only the narrow phase runs) until some node has moved
  // by more than s/2 along some axis since the last rebuild; the result is identical to
  // rebuilding every call (same candidates and active pairs, forces equal up to summation
  // order). Recommended: recommended_skin(h*) = 0.5 h*.
  double skin = 0;
  // With skin > 0: false (default) keeps the skin fixed; true makes `skin` the largest skin and
  // chooses, at every rebuild, the list's skin in [min(0.5 h*, skin), skin] that minimises the
  // modelled cost per call (rebuild cost over the calls it is expected to last, plus the stored
  // terms; contact/README.md §5). Exactness is the same: the list is rebuilt when a node has
  // moved half of the skin it was built with.
  bool adaptive_skin = false;
  // [-], in [0, 1): gap xi of the continuous-collision velocity filter
  // (ContactModel::filter_velocities, contact/README.md §7) as a fraction of h*: the impulses
  // hold the pairs near separation h*, and none comes closer than half of it (d_n / 2 for a pair
  // already inside) during a step. 0 (default): no filter. 0.1 guarantees that no two
  // non-adjacent triangles ever touch (gap >= 0.05 h*), at the price measured in
  // contact/README.md §7.
  double separation = 0;

  // Throws std::invalid_argument "contact.<key>: <problem> (got <value>)" for the first
  // out-of-range value.
  void validate() const;
};

// The recommended Verlet skin, 0.5 h* [m] (ContactParams::skin).
inline double recommended_skin(double thickness) { return 0.5 * thickness; }

// k_p = E t A / l^2 [N/m] (papers/physics.md §2): E [Pa], t [m], A mean triangle area [m^2], l mean
// edge length [m]. Throws std::invalid_argument if any argument is <= 0 or not finite.
double default_stiffness(double youngs_modulus, double thickness, double mean_triangle_area,
                         double mean_edge_length);
// Same with A and l taken from the mesh (total_area / #triangles, mean_edge_length).
double default_stiffness(const geometry::Mesh& mesh, double youngs_modulus, double thickness);

// Largest stable penalty stiffness, 0.25 m_min / dt^2 [N/m] (papers/physics.md §2), m_min the smallest
// finite positive nodal mass [kg], dt [s]. This is 1/16 of the single-spring limit 4 m/dt^2
// (omega dt <= 2 of central differences): the margin covers the membrane's own stiffness and
// several active pairs on one node (README.md §3). Throws std::invalid_argument if dt <= 0 or
// there is no finite positive mass.
double stable_stiffness(const std::vector<double>& nodal_masses, double dt);
// Largest stable time step for a given k_p [N/m]: dt = 0.5 sqrt(m_min / k_p) [s]
// (+infinity for k_p = 0).
double stable_time_step(const std::vector<double>& nodal_masses, double stiffness);
// Smallest finite positive entry [kg]; throws std::invalid_argument if there is none.
double smallest_mass(const std::vector<double>& nodal_masses);

// c_p = 2 zeta sqrt(k_p m_eff) [N s/m].
double damping_coefficient(double damping_ratio, double stiffness, double effective_mass);
// Largest overlap of an undamped penalty spring hit at normal speed v [m/s] by effective mass
// m [kg]: delta_max = v sqrt(m / k_p) [m] (energy: m v^2/2 = k_p delta^2/2). At the stability
// bound k_p = 0.25 m/dt^2 this is 2 v dt.
double impact_penetration(double speed, double effective_mass, double stiffness);

}  // namespace contact
