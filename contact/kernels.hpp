#pragma once
// Stateless narrow-phase kernels of the self-contact model (physics.md §2): the proximity
// geometry of a point-triangle or an edge-edge pair, and the penalty/damping/friction force of
// one active pair. Values in, values out; no mesh, no allocation. Positions [m], velocities [m/s].

namespace contact {

// Proximity of node A to triangle IJK (not containing A). The projection A' of A onto the
// triangle's plane has barycentric weights w = (w_I, w_J, w_K), sum 1; normal is the unit
// triangle normal oriented towards A (the triangle's own (J-I)x(K-I) direction if A lies exactly
// in the plane); distance = |(x_A - A').n| = |d|.
struct PointTriangleProximity {
  double distance = 0;  // |d| [m]
  double normal[3] = {0, 0, 0};
  double w[3] = {0, 0, 0};
};

// True (and out filled) if |d| < thickness and every w_m >= -inside_tolerance; false for a
// degenerate (zero-area) triangle.
bool point_triangle_proximity(const double* a, const double* i, const double* j, const double* k,
                              double thickness, double inside_tolerance, PointTriangleProximity& out);

// Proximity of edges PQ (points P(s) = p0 + s (p1 - p0)) and RS (R(t) = q0 + t (q1 - q0)),
// sharing no node: the closest points of the two lines; normal = (P(s) - R(t)) / |P(s) - R(t)|
// (the unit (p1-p0)x(q1-q0) if the edges intersect).
struct EdgeEdgeProximity {
  double distance = 0;  // |P(s) - R(t)| [m]
  double normal[3] = {0, 0, 0};
  double s = 0, t = 0;
};

// True (and out filled) if the closest points are interior to both edges (0 < s, t < 1) and
// closer than thickness. Nearly parallel edges (sin^2 of their angle < 1e-8) return false: their
// closest points are not unique and point-triangle pairs carry that contact.
bool edge_edge_proximity(const double* p0, const double* p1, const double* q0, const double* q1,
                         double thickness, EdgeEdgeProximity& out);

// One active pair acting on up to four nodes with weights alpha (point-triangle: 1, -w_I, -w_J,
// -w_K; edge-edge: 1-s, s, -(1-t), -t; the weights sum to 0, so forces conserve momentum). The
// gap is g = sum alpha_i x_i . n (= |d|), overlap delta = h* - g > 0; relative velocity
// v_rel = sum alpha_i v_i, v_N = v_rel . n; normal force F = max(k_p delta - c_p v_N, 0) with
// c_p = 2 zeta sqrt(k_p m_eff), m_eff = 1 / sum alpha_i^2 / m_i; friction
// f_T = -mu F v_T / max(|v_T|, v_eps). Node i receives alpha_i (F n + f_T).
struct PairForce {
  double normal_force = 0;      // F [N]
  double energy = 0;            // 0.5 k_p delta^2 [J]
  double dissipated_power = 0;  // (k_p delta - F) v_N - f_T . v_T [W], >= 0
  double friction_power = 0;    // -f_T . v_T [W], >= 0 (part of dissipated_power)
  double force[4][3] = {};      // force on each of the four nodes [N]
};

struct PairInput {
  const double* v[4] = {nullptr, nullptr, nullptr, nullptr};  // node velocities, or all null
  double alpha[4] = {0, 0, 0, 0};
  double inv_mass[4] = {0, 0, 0, 0};  // 1/m_i [1/kg] (0 for fixed nodes); unused if zeta = 0
  double normal[3] = {0, 0, 0};
  double overlap = 0;  // delta [m]
};

// stiffness k_p [N/m], damping_ratio zeta, friction mu, friction_velocity v_eps [m/s].
void pair_force(const PairInput& in, double stiffness, double damping_ratio, double friction,
                double friction_velocity, PairForce& out);

}  // namespace contact
