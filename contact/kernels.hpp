#pragma once
// Stateless narrow-phase kernels of the self-contact model (physics.md §2): the proximity
// geometry of a point-triangle or an edge-edge pair, and the penalty/damping/friction force of
// one active pair. Values in, values out; no mesh, no allocation. Defined inline (at the end of
// this header) so that the model's narrow-phase loops inline them. Positions [m], velocities [m/s].

#include <algorithm>
#include <cmath>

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
inline bool point_triangle_proximity(const double* a, const double* i, const double* j, const double* k,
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
inline bool edge_edge_proximity(const double* p0, const double* p1, const double* q0, const double* q1,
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
inline void pair_force(const PairInput& in, double stiffness, double damping_ratio, double friction,
                       double friction_velocity, PairForce& out);

// ---- definitions ----

namespace kernels_detail {

inline void sub(const double* a, const double* b, double* r) {
  r[0] = a[0] - b[0], r[1] = a[1] - b[1], r[2] = a[2] - b[2];
}
inline double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross(const double* a, const double* b, double* r) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace kernels_detail

inline bool point_triangle_proximity(const double* a, const double* i, const double* j, const double* k,
                                     double h, double tol, PointTriangleProximity& out) {
  using namespace kernels_detail;
  double e1[3], e2[3], p[3], n[3];
  sub(j, i, e1);
  sub(k, i, e2);
  sub(a, i, p);
  cross(e1, e2, n);
  const double nn = dot(n, n);
  if (!(nn > 0)) return false;
  const double inv_len = 1.0 / std::sqrt(nn);
  const double d = dot(p, n) * inv_len;  // signed distance to the plane
  if (!(std::abs(d) < h)) return false;
  // p = u e1 + v e2 + d n_hat  =>  u = (p x e2).n / |n|^2, v = (e1 x p).n / |n|^2
  double c[3];
  cross(p, e2, c);
  const double u = dot(c, n) / nn;
  cross(e1, p, c);
  const double v = dot(c, n) / nn;
  const double w0 = 1.0 - u - v;
  if (w0 < -tol || u < -tol || v < -tol) return false;
  const double sgn = d < 0 ? -inv_len : inv_len;
  out.distance = std::abs(d);
  out.normal[0] = sgn * n[0], out.normal[1] = sgn * n[1], out.normal[2] = sgn * n[2];
  out.w[0] = w0, out.w[1] = u, out.w[2] = v;
  return true;
}

inline bool edge_edge_proximity(const double* p0, const double* p1, const double* q0, const double* q1,
                                double h, EdgeEdgeProximity& out) {
  using namespace kernels_detail;
  double d1[3], d2[3], r[3];
  sub(p1, p0, d1);
  sub(q1, q0, d2);
  sub(p0, q0, r);
  const double a = dot(d1, d1), e = dot(d2, d2), b = dot(d1, d2);
  const double c = dot(d1, r), f = dot(d2, r);
  const double denom = a * e - b * b;  // |d1 x d2|^2
  if (!(denom > 1e-8 * a * e)) return false;
  // Early out before the divisions, exact: with denom > 0, a numerator <= 0 gives a quotient
  // <= 0 and a numerator >= denom a quotient >= 1 (rounding is monotone), so only pairs that
  // the interior test below rejects anyway are dropped here.
  const double ns = b * f - c * e, nt = a * f - b * c;
  if (!((ns > 0) & (ns < denom) & (nt > 0) & (nt < denom))) return false;
  const double s = ns / denom;
  const double t = nt / denom;
  if (!(s > 0 && s < 1 && t > 0 && t < 1)) return false;
  double diff[3];
  for (int m = 0; m < 3; ++m) diff[m] = r[m] + s * d1[m] - t * d2[m];
  const double dist2 = dot(diff, diff);
  if (!(dist2 < h * h)) return false;
  const double dist = std::sqrt(dist2);
  if (dist > 1e-12 * h) {
    for (int m = 0; m < 3; ++m) out.normal[m] = diff[m] / dist;
  } else {  // intersecting edges: the direction of the common normal, sign arbitrary
    double n[3];
    cross(d1, d2, n);
    const double len = std::sqrt(dot(n, n));
    for (int m = 0; m < 3; ++m) out.normal[m] = n[m] / len;
  }
  out.distance = dist;
  out.s = s, out.t = t;
  return true;
}

inline void pair_force(const PairInput& in, double k, double zeta, double mu, double v_eps, PairForce& out) {
  using namespace kernels_detail;
  const double* n = in.normal;
  const double elastic = k * in.overlap;
  double vrel[3] = {0, 0, 0};
  const bool moving = in.v[0] != nullptr;
  if (moving)
    for (int i = 0; i < 4; ++i)
      for (int m = 0; m < 3; ++m) vrel[m] += in.alpha[i] * in.v[i][m];
  const double vn = dot(vrel, n);
  double f = elastic;
  if (zeta > 0 && moving) {
    double inv_sum = 0;
    for (int i = 0; i < 4; ++i) inv_sum += in.alpha[i] * in.alpha[i] * in.inv_mass[i];
    if (inv_sum > 0) f -= 2.0 * zeta * std::sqrt(k / inv_sum) * vn;
  }
  f = std::max(f, 0.0);
  double ft[3] = {0, 0, 0};
  double friction_power = 0;
  if (mu > 0 && moving && f > 0) {
    double vt[3];
    for (int m = 0; m < 3; ++m) vt[m] = vrel[m] - vn * n[m];
    const double speed = std::sqrt(dot(vt, vt));
    const double scale = -mu * f / std::max(speed, v_eps);
    for (int m = 0; m < 3; ++m) ft[m] = scale * vt[m];
    friction_power = -dot(ft, vt);
  }
  out.normal_force = f;
  out.energy = 0.5 * k * in.overlap * in.overlap;
  out.friction_power = friction_power;
  out.dissipated_power = (elastic - f) * vn + friction_power;
  for (int i = 0; i < 4; ++i)
    for (int m = 0; m < 3; ++m) out.force[i][m] = in.alpha[i] * (f * n[m] + ft[m]);
}

}  // namespace contact
