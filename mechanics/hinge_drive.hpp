#pragma once
// Hinge drive (papers/physics.md §4 "Apply M as a zero-net-force couple on the node rings next to the
// hinge"): the deployment moment of a fold line applied to the spring-mass mesh, and the included
// fold angle measured from the current node positions.
//
// A fold joins link A and link B. Each link is seen through two node rings: the ring beside the
// fold line (the forces act there) and a ring further along the same link; the link axis is
// d = centroid(far ring) - centroid(near ring), pointing away from the fold. The hinge axis w is
// the unit vector about which d_A turns into d_B by the included angle
//   theta = atan2((d_A x d_B).w, d_A.d_B)  in [0, 2 pi)   (d projected on the plane normal to w)
// so theta = pi when straight, -> 0 when folded flat, > pi when over-straightened (the sign of the
// moment law, hinge::hinge_moment, then closes the fold back).
//
// The couple on a ring of nodes i with positions x_i, centroid c, r_i = x_i - c, is the
// minimum-norm force set with zero resultant and moment vector M w: f_i = mu x r_i with
// J mu = M w, J = sum_i (|r_i|^2 I - r_i r_i^T) (the ring's unit-mass inertia tensor). Its
// resultant is mu x sum r_i = 0, its moment about every point is M w. For a circular ring whose
// plane contains w this is the beam-bending distribution f_i = (M / sum rho_i^2) w x rho_i
// (axial forces growing linearly with the distance rho_i from the hinge axis). The opening couple
// is +M w on link B's near ring and -M w on link A's (action and reaction of the hinge moment),
// so the drive adds no net force and no net moment to the structure.
//
// Link couples (spread_over_links): the same moment spread over every node of each link in
// proportion to its mass, as the inertial field of a rigid rotation about the hinge point h (the
// centroid of the fold-line ring): f_i = m_i alpha x rho_i, rho_i = x_i - h,
// J_h alpha = M w with J_h = sum_i m_i (|rho_i|^2 I - rho_i rho_i^T), plus the pin force
// P = -sum_i f_i shared by the fold-line ring. Resultant zero, moment M w about every point (P acts
// through h, the ring's centroid). On a rigid link pinned at h this is exactly the force field of
// its angular acceleration alpha, so the link is turned about the hinge without being deformed.
// Needed where the rings beside the fold lie in the flattened fold zone: a couple on them must be
// carried by a lens ~ the layer gap thick, which it crushes (papers/hinge_law.md §7).
//
// Per-step use (allocation free), e.g. inside Simulation::set_extra_forces:
//   drive.apply(x, gauge_pressure_of_downstream_compartment, f);

#include "geometry/mesh.hpp"
#include "mechanics/hinge_law.hpp"

#include <cmath>
#include <vector>

namespace mechanics {

struct HingeRings {
  std::vector<int> near_a, far_a;  // link A: ring beside the fold line, ring further along A
  std::vector<int> near_b, far_b;  // link B: the same
};

class HingeDrive {
 public:
  // x0: #nodes*3 positions [m] of the configuration that orients the axis (e.g. the folded
  // state): hinge_axis [-] (any length > 0, e.g. ZFold::hinge_direction()) is flipped if needed so
  // that the fold angle of x0 lies in [0, pi]. Throws std::invalid_argument for empty rings, node
  // indices outside [0, num_nodes), a zero axis, or coincident ring centroids.
  HingeDrive(HingeRings rings, const geometry::Vec3& hinge_axis, const double* x0, int num_nodes,
             const hinge::HingeLaw& law);

  // Included fold angle theta [rad] in [0, 2 pi) at positions x (#nodes*3 [m]).
  double fold_angle(const double* x) const;
  // From now on the couple acts on whole links (see the header comment) instead of the near rings:
  // link_a, link_b the nodes of each link that can move (one of them empty: that link is clamped
  // and its share, the reaction, goes to its support), hinge_ring the nodes on the fold line
  // (they take the pin force), node_masses #nodes [kg] (including added point masses: a rigid
  // fitting turns with its link). The rings still define the fold angle. Throws
  // std::invalid_argument if both links or the ring are empty, for an index outside [0, #nodes)
  // or a non-positive mass.
  void spread_over_links(std::vector<int> link_a, std::vector<int> link_b, std::vector<int> hinge_ring,
                         const std::vector<double>& node_masses);
  bool spread_over_links() const { return !hinge_ring_.empty(); }
  // f += the opening couple of moment `moment` [N m] (negative closes) about the current axis.
  void add_couple(const double* x, double moment, double* f) const;
  // Re-aligns the hinge axis with d_A x d_B (sign kept continuous); keeps the old axis when the
  // links are within 1e-3 rad of parallel or anti-parallel.
  void update_axis(const double* x);
  // One step: update_axis(x); theta = fold_angle(x); M = hinge::hinge_moment(law, theta, p);
  // f += couple. p: gauge pressure [Pa] of the downstream compartment. Returns M [N m].
  double apply(const double* x, double gauge_pressure, double* f);

  const geometry::Vec3& axis() const { return axis_; }
  const HingeRings& rings() const { return rings_; }
  const hinge::HingeLaw& law() const { return law_; }
  double last_angle() const { return last_angle_; }    // theta of the last apply [rad]
  double last_moment() const { return last_moment_; }  // M of the last apply [N m]
  // Checkpoint: the axis carries its sign from step to step; the moment is written to history.csv.
  template <class A>
  void state(A& a) {
    a.section("hinge");
    a.io_doubles(axis_.data(), 3).io(last_angle_).io(last_moment_);
  }

 private:
  geometry::Vec3 link_direction(const std::vector<int>& near, const std::vector<int>& far,
                                const double* x) const;

  HingeRings rings_;
  std::vector<int> link_a_, link_b_, hinge_ring_;  // empty: the couple acts on the near rings
  std::vector<double> weight_a_, weight_b_;      // node masses of link_a_, link_b_ [kg]
  hinge::HingeLaw law_;
  geometry::Vec3 axis_;
  double last_angle_ = M_PI, last_moment_ = 0;
};

// Centroid [m] of the nodes `nodes` at positions x (#nodes*3 [m]).
geometry::Vec3 ring_centroid(const std::vector<int>& nodes, const double* x);

// Nodes of a tube mesh (reference axis along +z, see geometry/components.hpp) on the node level
// nearest to the axial position z [m]: the reference nodes whose z differs from that level by at
// most tol [m] and whose distance from the axis is at least min_radius [m] (min_radius = 0.99 r
// keeps wall nodes only, without cap or bulkhead interiors). Sorted; throws if none is found.
std::vector<int> tube_ring_nodes(const geometry::Mesh& reference, double z, double min_radius,
                                 double tol = 1e-9);

}  // namespace mechanics
