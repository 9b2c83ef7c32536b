// The continuous-collision velocity filter of the contact model (contact/README.md §7): after
// the velocity update of central differences and before x_{n+1} = x_n + dt v_{n+1/2}, no
// candidate pair may come closer than its floor during the straight step. Detection by
// conservative advancement on closest-point distances (the distance of two primitives changes
// by at most the sum of their nodes' largest relative displacements, Mirtich 1996; the additive
// form of Li, Kaufman & Jiang 2021); response by inelastic normal impulses (Bridson, Fedkiw &
// Anderson 2002, §7.2), then rigid impact zones (§7.4) and, as the last resort that makes the
// guarantee unconditional, by stopping the nodes of the pairs still flagged (x_{n+1} = x_n, which
// was clear).

#include "contact/contact_model.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace contact {

namespace {

using kernels_detail::dot;

// Closest points P(s) = p0 + s (p1 - p0), Q(t) = q0 + t (q1 - q0) of two closed segments
// (s, t in [0, 1]; a point is a segment with p0 = p1); returns |P(s) - Q(t)| [m] and diff = P - Q.
double closest_segment_points(const double* p0, const double* p1, const double* q0, const double* q1, double& s,
                              double& t, double* diff) {
  double d1[3], d2[3], r[3];
  for (int m = 0; m < 3; ++m) d1[m] = p1[m] - p0[m], d2[m] = q1[m] - q0[m], r[m] = p0[m] - q0[m];
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  auto clamp01 = [](double v) { return v < 0 ? 0.0 : v > 1 ? 1.0 : v; };
  const double tiny = 1e-300;
  if (a <= tiny && e <= tiny) {
    s = t = 0;
  } else if (a <= tiny) {
    s = 0, t = clamp01(f / e);
  } else {
    const double c = dot(d1, r);
    if (e <= tiny) {
      t = 0, s = clamp01(-c / a);
    } else {
      const double b = dot(d1, d2), denom = a * e - b * b;
      s = denom > 0 ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) t = 0, s = clamp01(-c / a);
      else if (t > 1) t = 1, s = clamp01((b - c) / a);
    }
  }
  for (int m = 0; m < 3; ++m) diff[m] = r[m] + s * d1[m] - t * d2[m];
  return std::sqrt(dot(diff, diff));
}

// The root of node a's impact zone (path halving).
int zone_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

constexpr int max_zone_rounds = 32;

// One candidate as four nodes: point-triangle (A; I, J, K) or edge-edge (P0, P1; Q0, Q1).
struct Quad {
  bool edge_edge;
  int node[4];
};

// Distance of the pair at x + tau u [m]; alpha (weights, sum 0) and the unit normal n from the
// second primitive to the first, so that sum alpha_i x_i = d n.
double quad_distance(const Quad& q, const double* x, const double* u, double tau, double* alpha, double* n) {
  double p[4][3];
  for (int k = 0; k < 4; ++k)
    for (int m = 0; m < 3; ++m) p[k][m] = x[3 * q.node[k] + m] + tau * u[3 * q.node[k] + m];
  double d = 0, diff[3] = {0, 0, 0};
  if (q.edge_edge) {
    double s = 0, t = 0;
    d = closest_segment_points(p[0], p[1], p[2], p[3], s, t, diff);
    if (alpha) alpha[0] = 1 - s, alpha[1] = s, alpha[2] = -(1 - t), alpha[3] = -t;
  } else {
    PointTriangleProximity pt;
    if (point_triangle_proximity(p[0], p[1], p[2], p[3], std::numeric_limits<double>::infinity(), pt)) {
      d = pt.distance;
      for (int m = 0; m < 3; ++m) diff[m] = d * pt.normal[m];
      if (alpha) alpha[0] = 1, alpha[1] = -pt.w[0], alpha[2] = -pt.w[1], alpha[3] = -pt.w[2];
    } else {  // a degenerate (zero-area) triangle: the closest of its sides
      d = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) {
        const int i = 1 + k, j = 1 + (k + 1) % 3;
        double s = 0, t = 0, dd[3];
        const double dk = closest_segment_points(p[0], p[0], p[i], p[j], s, t, dd);
        if (dk < d) {
          d = dk;
          for (int m = 0; m < 3; ++m) diff[m] = dd[m];
          if (alpha) alpha[0] = 1, alpha[i] = -(1 - t), alpha[j] = -t, alpha[1 + (k + 2) % 3] = 0;
        }
      }
    }
  }
  if (n) {
    const double inv = d > 0 ? 1 / d : 0.0;
    for (int m = 0; m < 3; ++m) n[m] = diff[m] * inv;
  }
  return d;
}

// How a candidate moves over the step: the floor, and whether it may breach the target.
struct Verdict {
  bool flagged = false;
  double d0 = 0;       // distance at x_n [m]
  double floor = 0;    // filter_floor(d0, xi) [m]
  double tau_hit = 0;  // the step fraction of the sample that fell below the target
};

// Conservative advancement: with l the largest relative displacement of a point of the first
// primitive plus that of the second (the four steps less their mean: a common translation does
// not change the distance), d(tau) >= d(tau_k) - l (tau - tau_k). Advancing by
// (d(tau_k) - floor) / l therefore never skips a breach of the floor; the pair is flagged when a
// sample falls below target (> floor), which bounds the samples by l / (target - floor) (capped
// at 64: undecided counts as flagged). Unflagged => d > floor on the whole step.
// l of the pair: the largest relative step of a point of each primitive, summed [m].
double relative_reach(const Quad& q, const double* u) {
  double mean[3] = {0, 0, 0};
  for (int k = 0; k < 4; ++k)
    for (int m = 0; m < 3; ++m) mean[m] += 0.25 * u[3 * q.node[k] + m];
  auto rel = [&](int k) {
    const double* uk = u + 3 * q.node[k];
    const double a = uk[0] - mean[0], b = uk[1] - mean[1], c = uk[2] - mean[2];
    return std::sqrt(a * a + b * b + c * c);
  };
  return q.edge_edge ? std::max(rel(0), rel(1)) + std::max(rel(2), rel(3))
                     : rel(0) + std::max(rel(1), std::max(rel(2), rel(3)));
}

// A lower bound of the pair's distance at x [m]: the distance to the triangle's plane, or between
// the two edges' bounding boxes. With target = (xi / 2 + d0) / 2 (judge), a pair with
// bound > xi / 2 + 2 l is clear (d0 - l > target) without its distance.
double distance_lower_bound(const Quad& q, const double* x) {
  const double* p[4] = {x + 3 * q.node[0], x + 3 * q.node[1], x + 3 * q.node[2], x + 3 * q.node[3]};
  if (!q.edge_edge) {
    double e1[3], e2[3], n[3], r[3];
    for (int m = 0; m < 3; ++m) e1[m] = p[2][m] - p[1][m], e2[m] = p[3][m] - p[1][m], r[m] = p[0][m] - p[1][m];
    kernels_detail::cross(e1, e2, n);
    const double nn = dot(n, n);
    return nn > 0 ? std::abs(dot(r, n)) / std::sqrt(nn) : 0.0;
  }
  double g2 = 0;
  for (int m = 0; m < 3; ++m) {
    const double lo1 = std::min(p[0][m], p[1][m]), hi1 = std::max(p[0][m], p[1][m]);
    const double lo2 = std::min(p[2][m], p[3][m]), hi2 = std::max(p[2][m], p[3][m]);
    const double gap = std::max({0.0, lo2 - hi1, lo1 - hi2});
    g2 += gap * gap;
  }
  return std::sqrt(g2);
}

// Plane (or line-line) certificate, tight for sliding contact where the advancement below needs
// l / (d0 - floor) samples: with linear node motion the triple product
//   f(tau) = (x_A - x_I) . ((x_J - x_I) x (x_K - x_I))   (point-triangle), or
//   f(tau) = (x_Q0 - x_P0) . ((x_P1 - x_P0) x (x_Q1 - x_Q0))   (edge-edge)
// is a cubic in tau with exactly computable coefficients, and |f| / |N(tau)| (N the cross product,
// a quadratic) is the distance to the triangle's plane (between the two lines), a lower bound
// of the pair's distance. If f keeps its sign on [0, 1] and min |f| > floor (|N_0| + |N_1| +
// |N_2|) >= floor |N(tau)|, the pair stays above floor on the whole step. The minimum of |f|
// over [0, 1] is at an end or at a root of f' (between them f is monotone, so a sign change
// shows between consecutive points). Rounding: the bound is padded by 1e-10 relative.
bool plane_certificate(const Quad& q, const double* x, const double* u, double floor) {
  const int* nd = q.node;
  double r0[3], dr[3], a0[3], da[3], b0[3], db[3];
  for (int m = 0; m < 3; ++m) {
    if (!q.edge_edge) {  // r = A - I, a = J - I, b = K - I
      r0[m] = x[3 * nd[0] + m] - x[3 * nd[1] + m], dr[m] = u[3 * nd[0] + m] - u[3 * nd[1] + m];
      a0[m] = x[3 * nd[2] + m] - x[3 * nd[1] + m], da[m] = u[3 * nd[2] + m] - u[3 * nd[1] + m];
      b0[m] = x[3 * nd[3] + m] - x[3 * nd[1] + m], db[m] = u[3 * nd[3] + m] - u[3 * nd[1] + m];
    } else {  // r = Q0 - P0, a = P1 - P0, b = Q1 - Q0
      r0[m] = x[3 * nd[2] + m] - x[3 * nd[0] + m], dr[m] = u[3 * nd[2] + m] - u[3 * nd[0] + m];
      a0[m] = x[3 * nd[1] + m] - x[3 * nd[0] + m], da[m] = u[3 * nd[1] + m] - u[3 * nd[0] + m];
      b0[m] = x[3 * nd[3] + m] - x[3 * nd[2] + m], db[m] = u[3 * nd[3] + m] - u[3 * nd[2] + m];
    }
  }
  double n0[3], n1[3], n1b[3], n2[3];
  kernels_detail::cross(a0, b0, n0);
  kernels_detail::cross(a0, db, n1);
  kernels_detail::cross(da, b0, n1b);
  kernels_detail::cross(da, db, n2);
  for (int m = 0; m < 3; ++m) n1[m] += n1b[m];
  const double c0 = dot(r0, n0), c1 = dot(r0, n1) + dot(dr, n0), c2 = dot(r0, n2) + dot(dr, n1), c3 = dot(dr, n2);
  const double n_max = std::sqrt(dot(n0, n0)) + std::sqrt(dot(n1, n1)) + std::sqrt(dot(n2, n2));
  auto f = [&](double t) { return c0 + t * (c1 + t * (c2 + t * c3)); };
  double pts[4] = {0, 1, -1, -1};
  int np = 2;
  // roots of f' = c1 + 2 c2 t + 3 c3 t^2 inside (0, 1)
  const double qa = 3 * c3, qb = 2 * c2, qc = c1;
  if (std::abs(qa) > 1e-300) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      for (double t : {(-qb - sq) / (2 * qa), (-qb + sq) / (2 * qa)})
        if (t > 0 && t < 1) pts[np++] = t;
    }
  } else if (std::abs(qb) > 1e-300) {
    const double t = -qc / qb;
    if (t > 0 && t < 1) pts[np++] = t;
  }
  std::sort(pts, pts + np);
  const double scale = std::abs(c0) + std::abs(c1) + std::abs(c2) + std::abs(c3);
  const double need = floor * n_max * (1 + 1e-10) + 1e-12 * scale;
  const double f0 = f(pts[0]);
  for (int k = 0; k < np; ++k) {
    const double fk = f(pts[k]);
    if ((fk > 0) != (f0 > 0) || !(std::abs(fk) > need)) return false;
  }
  return true;
}

// Separating-slab certificate, tight for layers sliding over each other with their edges
// parallel (mirror-folded layers: the line-line distance of the plane certificate is undefined
// there): for any unit n the distance of the two primitives (convex hulls of their nodes) is at
// least s(tau) = min over the first's nodes of n.x_i(tau) - max over the second's of n.x_j(tau).
// With straight node steps each n.x(tau) is linear, so s (a minimum of linear functions less a
// maximum of linear functions) is concave and least at tau = 0 or 1: s(0) > floor and s(1) > floor
// prove d > floor on the whole step. n: the closest-point normal at x_n (second to first), where
// s(0) = d0 whenever the closest points are a face and its normal or two parallel edges.
bool slab_certificate(const Quad& q, const double* x, const double* u, const double* n, double floor) {
  const int first = q.edge_edge ? 2 : 1;  // nodes [0, first) are the first primitive's
  double lo0 = INFINITY, lo1 = INFINITY, hi0 = -INFINITY, hi1 = -INFINITY;
  for (int k = 0; k < 4; ++k) {
    const double* xk = x + 3 * q.node[k];
    const double* uk = u + 3 * q.node[k];
    const double s0 = xk[0] * n[0] + xk[1] * n[1] + xk[2] * n[2];
    const double s1 = s0 + uk[0] * n[0] + uk[1] * n[1] + uk[2] * n[2];
    if (k < first) lo0 = std::min(lo0, s0), lo1 = std::min(lo1, s1);
    else hi0 = std::max(hi0, s0), hi1 = std::max(hi1, s1);
  }
  // rounding: each projection carries ~|x| eps, far below the pad of 1e-10 of the floor
  const double pad = 1e-10 * floor;
  return lo0 - hi0 > floor + pad && lo1 - hi1 > floor + pad;
}

Verdict judge(const Quad& q, const double* x, const double* u, double xi, double l) {
  Verdict v;
  double n[3];
  v.d0 = quad_distance(q, x, u, 0.0, nullptr, n);
  // Above xi / 2 the floor is xi / 2 and the pair is flagged once it may lose half of its gap
  // above the floor: the impulses (filter_velocities) aim at xi, so an impulse leaves a margin of
  // at least xi / 4 (0.05 xi at the floor) to the flag, room for a sliding pair's certificate.
  // A pair already inside xi / 2 (a start inside) keeps the hard floor d0 / 2 and is flagged
  // once it may lose 0.1 % of d0, so that it cannot creep by halves.
  v.floor = filter_floor(v.d0, xi);
  const double target = v.d0 >= 0.5 * xi ? 0.5 * (v.floor + v.d0) : 0.999 * v.d0;
  if (!(v.d0 > 0)) {  // touching already (not from a clear start): it must not move at all
    v.flagged = l > 0;
    return v;
  }
  if (v.d0 - l > target) return v;
  if (plane_certificate(q, x, u, target)) return v;
  if (slab_certificate(q, x, u, n, target)) return v;
  double tau = 0, d = v.d0;
  for (int sample = 0; sample < 64; ++sample) {
    tau += (d - v.floor) / l;
    if (tau >= 1) return v;
    d = quad_distance(q, x, u, tau, nullptr, nullptr);
    if (d < target) break;
  }
  v.flagged = true;
  v.tau_hit = std::min(tau, 1.0);
  return v;
}

}  // namespace

// One scan of the candidates: visit every flagged pair. A verdict is a function of x, xi and the
// steps of the pair's four nodes alone, so after the first scan of a step a pair is judged again
// only if it was flagged in the previous scan or one of its nodes' steps has changed since that
// scan began (touch_step: the impulses, the zones, the stops); the others keep their verdict,
// unflagged. A step where nothing is flagged costs one full scan, not three.
template <class Visit>
void ContactModel::for_each_unsafe(const double* x, const double* u, Visit visit) {
  const double xi = filter_separation_;
  const int k = ++scan_, prev = k - 1;
  const bool first = k == scan_first_;  // the step's first scan: every stored pair
  const int* changed = changed_scan_.data();
  auto unchanged = [&](int a, int b, int c, int d) {
    return changed[a] < prev && changed[b] < prev && changed[c] < prev && changed[d] < prev;
  };
  const double* len = step_len_.data();
  const double* moved = moved_.data();
  // One candidate: clear by the carried bound (first scan), by the plane or box bound, or judged.
  // lower: the candidate's carried distance bound at x (updated on the first scan).
  auto scan_one = [&](const Quad& q, double& lower, int& flag_scan) {
    const int* nd = q.node;
    if (!first && flag_scan != prev && unchanged(nd[0], nd[1], nd[2], nd[3])) return;
    const double l_first = q.edge_edge ? std::max(len[nd[0]], len[nd[1]]) : len[nd[0]];
    const double l_second = q.edge_edge ? std::max(len[nd[2]], len[nd[3]]) : std::max(len[nd[1]], std::max(len[nd[2]], len[nd[3]]));
    if (first) {  // the bound of the last call less the motion since: d0 >= lower
      const double m_first = q.edge_edge ? std::max(moved[nd[0]], moved[nd[1]]) : moved[nd[0]];
      const double m_second =
          q.edge_edge ? std::max(moved[nd[2]], moved[nd[3]]) : std::max(moved[nd[1]], std::max(moved[nd[2]], moved[nd[3]]));
      lower -= m_first + m_second;  // NaN or -1 - ...: no bound
    }
    if (l_first == 0 && l_second == 0) return;
    // L = l_first + l_second (the largest node step of each primitive) bounds the change of the
    // distance over the step as l does, so d0 >= lower > xi/2 + 2 L clears the pair as judge's
    // first test would (d0 - L > target = (xi/2 + d0) / 2)
    if (first && lower > 0.5 * xi + 2 * (l_first + l_second)) return;
    const double l = relative_reach(q, u);
    const double bound = distance_lower_bound(q, x);
    if (first) lower = std::max(lower, bound);
    if (bound > 0.5 * xi + 2 * l) return;
    const Verdict vd = judge(q, x, u, xi, l);
    if (first) lower = vd.d0;
    if (!vd.flagged) return;
    flag_scan = k;
    visit(q, vd);
  };
  for (int i = 0; i < static_cast<int>(pt_candidates_.size()); ++i) {
    const PtCandidate& c = pt_candidates_[i];
    scan_one(Quad{false, {c.node, c.tri[0], c.tri[1], c.tri[2]}}, pt_lower_[i], pt_flag_scan_[i]);
  }
  for (int i = 0; i < static_cast<int>(ee_candidates_.size()); ++i) {
    const EeCandidate& c = ee_candidates_[i];
    scan_one(Quad{true, {c.p[0], c.p[1], c.q[0], c.q[1]}}, ee_lower_[i], ee_flag_scan_[i]);
  }
}

// Each zone (a tree of zone_parent_) as a rigid body: mass M, centre c, momentum P, angular
// momentum L about c, inertia I; V = P / M, omega = I^-1 L; node i's step is the exact rigid
// motion dt V + (R(omega dt) - 1)(x_i - c) (Rodrigues), so x_{n+1} is a rotated and shifted copy
// of the zone at x_n and sum m_i v_i = P exactly. A zone with a held node (inverse mass 0) is held.
void ContactModel::move_zones_rigidly(const double* x, double* v, double dt) {
  const int n = num_nodes_;
  zone_members_.clear();
  for (int i = 0; i < n; ++i)
    if (zone_parent_[i] >= 0) zone_members_.push_back(i);
  std::sort(zone_members_.begin(), zone_members_.end(), [&](int a, int b) {
    const int ra = zone_root(zone_parent_, a), rb = zone_root(zone_parent_, b);
    return ra != rb ? ra < rb : a < b;
  });
  int zones = 0;
  for (std::size_t begin = 0; begin < zone_members_.size();) {
    const int root = zone_root(zone_parent_, zone_members_[begin]);
    std::size_t end = begin;
    while (end < zone_members_.size() && zone_root(zone_parent_, zone_members_[end]) == root) ++end;
    ++zones;
    bool held = false;
    double M = 0, c[3] = {0, 0, 0}, P[3] = {0, 0, 0};
    for (std::size_t k = begin; k < end; ++k) {
      const int a = zone_members_[k];
      if (inv_mass_[a] == 0) held = true;
      const double m = held ? 0.0 : 1.0 / inv_mass_[a];
      M += m;
      for (int d = 0; d < 3; ++d) c[d] += m * x[3 * a + d], P[d] += m * v[3 * a + d];
    }
    double Vz[3] = {0, 0, 0}, w[3] = {0, 0, 0};
    if (!held && M > 0) {
      for (int d = 0; d < 3; ++d) c[d] /= M, Vz[d] = P[d] / M;
      Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
      Eigen::Vector3d L = Eigen::Vector3d::Zero();
      for (std::size_t k = begin; k < end; ++k) {
        const int a = zone_members_[k];
        const double m = 1.0 / inv_mass_[a];
        const Eigen::Vector3d r(x[3 * a] - c[0], x[3 * a + 1] - c[1], x[3 * a + 2] - c[2]);
        const Eigen::Vector3d va(v[3 * a], v[3 * a + 1], v[3 * a + 2]);
        I += m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
        L += m * r.cross(va);
      }
      // A zone on a line has no inertia about it: the pseudo-inverse spins it about no axis it lacks.
      const Eigen::Vector3d omega = I.completeOrthogonalDecomposition().solve(L);
      if (omega.allFinite())
        for (int d = 0; d < 3; ++d) w[d] = omega[d];
    }
    const Eigen::Vector3d axis_angle = Eigen::Vector3d(w[0], w[1], w[2]) * dt;
    const double theta = axis_angle.norm();
    // The chord x + tau (R - 1) r of a rotation by theta contracts every distance of the zone by
    // at most |1 - tau + tau e^{i theta}| >= cos(theta / 2) (at tau = 1/2), held zones by none.
    zone_contraction_[root] = held ? 1.0 : std::cos(0.5 * std::min(theta, M_PI));
    const Eigen::Matrix3d R = theta > 0 ? Eigen::AngleAxisd(theta, axis_angle / theta).toRotationMatrix()
                                        : Eigen::Matrix3d::Identity();
    for (std::size_t k = begin; k < end; ++k) {
      const int a = zone_members_[k];
      double l2 = 0;
      if (held) {
        for (int d = 0; d < 3; ++d) v[3 * a + d] = 0;
      } else {
        const Eigen::Vector3d r(x[3 * a] - c[0], x[3 * a + 1] - c[1], x[3 * a + 2] - c[2]);
        const Eigen::Vector3d turn = R * r - r;
        for (int d = 0; d < 3; ++d) v[3 * a + d] = Vz[d] + turn[d] / dt;
      }
      for (int d = 0; d < 3; ++d) {
        step_[3 * a + d] = dt * v[3 * a + d];
        l2 += step_[3 * a + d] * step_[3 * a + d];
      }
      step_len_[a] = std::sqrt(l2);
      changed_scan_[a] = scan_;
    }
    begin = end;
  }
  filter_stats_.impact_zones = zones;
  filter_stats_.zone_nodes = static_cast<int>(zone_members_.size());
}

// A pair whose four nodes move in one rigid zone: its distance on the step stays >= c d0, c the
// zone's chord contraction (move_zones_rigidly), so it is safe if c d0 is above its floor (xi, or
// d0/2 inside xi), with a margin for round-off. The judge may not see it: sliding a rigid zone
// at d0 just above xi leaves it too little room to advance in its 64 samples.
bool ContactModel::settled_by_zone(const int* node, double d0) {
  if (zone_parent_.empty() || zone_parent_[node[0]] < 0) return false;
  const int root = zone_root(zone_parent_, node[0]);
  for (int k = 1; k < 4; ++k)
    if (zone_parent_[node[k]] < 0 || zone_root(zone_parent_, node[k]) != root) return false;
  return zone_contraction_[root] * d0 * (1 - 1e-12) >= filter_floor(d0, filter_separation_);
}

const FilterStats& ContactModel::filter_velocities(const double* x, double* v, double dt) {
  filter_stats_ = FilterStats{};
  // s: the skin of the stored list (ContactParams::skin, or the adaptive skin's choice)
  const double h = params_.thickness, s = params_.skin > 0 && candidates_valid_ ? skin_ : params_.skin;
  filter_separation_ = params_.separation * h;
  if (filter_separation_ <= 0) return filter_stats_;
  if (inv_mass_.empty()) throw std::logic_error("ContactModel::filter_velocities: needs nodal masses (call set_masses)");
  const auto t0 = std::chrono::steady_clock::now();
  const int n = num_nodes_;
  step_.resize(3 * n);
  step_len_.resize(n);
  double d_step = 0;
  for (int i = 0; i < n; ++i) {
    double l2 = 0;
    for (int m = 0; m < 3; ++m) {
      step_[3 * i + m] = dt * v[3 * i + m];
      l2 += step_[3 * i + m] * step_[3 * i + m];
    }
    step_len_[i] = std::sqrt(l2);
    d_step = std::max(d_step, step_len_[i]);
  }
  // Coverage of the stored list (built at X with inflation r = h* (skin 0: X = x_n) or h* + s):
  // a pair that comes within xi on the step had, at X, a distance <= xi + 2 (D_n + D_step)
  // (every point of a primitive stays within D_n + D_step of its place at X, D_n = max |x_n - X|).
  const double d_n = s > 0 && candidates_valid_ ? displacement_since_rebuild(x) : 0.0;
  const double reach = filter_separation_ + 2 * (d_n + d_step);
  if (!(reach < (s > 0 ? h + s : h))) {
    double xmax = 0;
    for (int i = 0; i < 3 * n; ++i) xmax = std::max(xmax, std::abs(x[i]));
    const double slack = 16 * DBL_EPSILON * (xmax + h + s);
    const double r = std::max(s > 0 ? h + s : h, filter_separation_ + 2 * d_step) + slack;
    rebuild_candidates(x, r);
    if (s > 0) {
      x_rebuild_.assign(x, x + 3 * n);
      candidates_valid_ = true;  // inflation >= h* + s at x_n: a valid Verlet list
      skin_ = s;
      calls_since_rebuild_ = 0;
    }
    filter_stats_.candidates_rebuilt = true;
  }
  // Impulse passes: for each flagged pair, with the closest points and normal at x_n, the
  // relative normal velocity v_N = sum alpha_i v_i . n is raised to -(d0 - xi) / (2 dt) (the
  // pair may use up half of its spare gap above xi in this step) or, inside xi, to
  // +0.1 (xi - d0) / dt (it recedes by a tenth of its deficit: pairs held by the filter drift
  // back to xi instead of resting at the floor, where no certificate has room) by the impulse J n alpha_i / m_i on node i, J = m_eff (v_N* - v_N), m_eff = 1 / sum alpha_i^2 / m_i. sum alpha_i = 0 keeps the linear
  // momentum, sum alpha_i x_i = d n (parallel to n) the angular momentum; an approaching pair's
  // impulse is inelastic (the kinetic energy falls), a receding one inside xi may add a little
  // (booked by CentralDifference::apply_filter like the rest).
  // The carried distance bounds: valid for the same list, lowered by each node's motion since.
  // The scan stamps run on from step to step (a stamp from an earlier step reads as "not this
  // step"), so they are reset only with a new list or before they overflow.
  if (lower_list_ != rebuilds_ || x_last_filter_.size() != static_cast<std::size_t>(3 * n) || scan_ > (1 << 30)) {
    pt_lower_.assign(pt_candidates_.size(), -1.0);
    ee_lower_.assign(ee_candidates_.size(), -1.0);
    moved_.assign(n, 0.0);
    lower_list_ = rebuilds_;
    scan_ = -1;
    changed_scan_.assign(n, -2);
    pt_flag_scan_.assign(pt_candidates_.size(), -2);
    ee_flag_scan_.assign(ee_candidates_.size(), -2);
  } else {
    for (int i = 0; i < n; ++i) {
      const double a = x[3 * i] - x_last_filter_[3 * i], b = x[3 * i + 1] - x_last_filter_[3 * i + 1],
                   c = x[3 * i + 2] - x_last_filter_[3 * i + 2];
      moved_[i] = std::sqrt(a * a + b * b + c * c);
    }
  }
  x_last_filter_.assign(x, x + 3 * n);
  scan_first_ = scan_ + 1;
  std::vector<double>& before = scratch_velocity_;
  bool copied = false;
  auto remember = [&]() {
    if (!copied) before.assign(v, v + 3 * n), copied = true;
  };
  // The kinetic energy the filter changed (if it changed v) and the time it took.
  auto finish = [&](bool changed) -> const FilterStats& {
    if (changed) {
      double dk = 0;
      for (int i = 0; i < n; ++i) {
        const double mi = inv_mass_[i] > 0 ? 1 / inv_mass_[i] : 0.0;
        for (int m = 0; m < 3; ++m) dk += 0.5 * mi * (v[3 * i + m] * v[3 * i + m] - before[3 * i + m] * before[3 * i + m]);
      }
      filter_stats_.kinetic_change = dk;
    }
    filter_stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return filter_stats_;
  };
  // the pass after the last impulse pass only counts what is left (the zone round rescans anyway)
  bool clear = false;  // a scan found nothing flagged: every pair is settled
  for (int pass = 0; pass <= max_filter_passes; ++pass) {
    const bool last_pass = pass == max_filter_passes;
    int flagged = 0;
    for_each_unsafe(x, step_.data(), [&](const Quad& q, const Verdict& vd) {
      ++flagged;
      // the geometry at x_n: sum alpha_i x_i = d n there, so the impulse has no moment
      double alpha[4] = {0, 0, 0, 0}, nrm[3];
      quad_distance(q, x, step_.data(), 0.0, alpha, nrm);
      double vn = 0, w = 0;
      for (int k = 0; k < 4; ++k) {
        const double* vk = v + 3 * q.node[k];
        vn += alpha[k] * (vk[0] * nrm[0] + vk[1] * nrm[1] + vk[2] * nrm[2]);
        w += alpha[k] * alpha[k] * inv_mass_[q.node[k]];
      }
      const double spare = vd.d0 - filter_separation_;
      const double target = spare >= 0 ? -0.5 * spare / dt : -0.1 * spare / dt;
      if (last_pass) {
        ++filter_stats_.unresolved_pairs;
        filter_stats_.unresolved_receding += !(vn < target);
        return;
      }
      if (!(vn < target) || !(w > 0)) return;
      remember();
      const double J = (target - vn) / w;
      for (int k = 0; k < 4; ++k) {
        const int a = q.node[k];
        const double g = J * alpha[k] * inv_mass_[a];
        double l2 = 0;
        for (int m = 0; m < 3; ++m) {
          v[3 * a + m] += g * nrm[m];
          step_[3 * a + m] = dt * v[3 * a + m];
          l2 += step_[3 * a + m] * step_[3 * a + m];
        }
        step_len_[a] = std::sqrt(l2);
        changed_scan_[a] = scan_;
      }
      ++filter_stats_.impulses;
    });
    if (pass == 0) filter_stats_.flagged_pairs = flagged;
    clear = flagged == 0;
    if (clear || last_pass) break;
    filter_stats_.passes = pass + 1;
  }
  if (clear) return finish(copied);
  // Rigid impact zones (Provot 1997; Bridson, Fedkiw & Anderson 2002, §7.4): the nodes of the
  // pairs still flagged are joined into zones, each moved as one rigid body over the step (its
  // linear momentum exactly and its angular momentum to O(omega dt) kept), in which no distance
  // changes but by the chord of the rotation (< theta^2/8 relative, theta = |omega| dt), so
  // pairs within a zone are settled. A zone's new motion may flag pairs with its neighbours, which
  // then join it: rounds until none is flagged. The node stops below stay the last resort.
  zone_parent_.assign(n, -1);
  zone_contraction_.assign(n, 0.0);
  for (int round = 0; round < max_zone_rounds; ++round) {
    int flagged = 0;
    for_each_unsafe(x, step_.data(), [&](const Quad& q, const Verdict& vd) {
      if (settled_by_zone(q.node, vd.d0)) return;
      ++flagged;
      int root = -1;
      for (int a : q.node) {
        if (zone_parent_[a] < 0) zone_parent_[a] = a;
        const int ra = zone_root(zone_parent_, a);
        if (root < 0) root = ra;
        else if (ra != root) zone_parent_[ra] = root;
      }
    });
    if (flagged == 0) break;
    remember();
    filter_stats_.zone_rounds = round + 1;
    move_zones_rigidly(x, v, dt);
  }
  // Last resort: stop the nodes of every pair still flagged until none is. Each round stops at
  // least one moving node (a pair whose four nodes are stopped keeps its distance d0 > floor),
  // so it ends, at the latest with x_{n+1} = x_n.
  frozen_.assign(n, 0);
  for (;;) {
    int stopped = 0;
    for_each_unsafe(x, step_.data(), [&](const Quad& q, const Verdict& vd) {
      if (settled_by_zone(q.node, vd.d0)) return;
      for (int a : q.node) {
        if (frozen_[a]) continue;
        remember();
        frozen_[a] = 1;
        if (zone_parent_[a] >= 0) zone_contraction_[zone_root(zone_parent_, a)] = 0;  // no longer rigid
        ++stopped;
        for (int m = 0; m < 3; ++m) v[3 * a + m] = 0, step_[3 * a + m] = 0;
        step_len_[a] = 0;
        changed_scan_[a] = scan_;
      }
    });
    filter_stats_.frozen_nodes += stopped;
    if (stopped == 0) break;
  }
  return finish(copied);
}

}  // namespace contact
