#include "contact/kernels.hpp"

#include <algorithm>
#include <cmath>

namespace contact {

namespace {

inline void sub(const double* a, const double* b, double* r) {
  r[0] = a[0] - b[0], r[1] = a[1] - b[1], r[2] = a[2] - b[2];
}
inline double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross(const double* a, const double* b, double* r) {
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

bool point_triangle_proximity(const double* a, const double* i, const double* j, const double* k,
                              double h, double tol, PointTriangleProximity& out) {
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

bool edge_edge_proximity(const double* p0, const double* p1, const double* q0, const double* q1,
                         double h, EdgeEdgeProximity& out) {
  double d1[3], d2[3], r[3];
  sub(p1, p0, d1);
  sub(q1, q0, d2);
  sub(p0, q0, r);
  const double a = dot(d1, d1), e = dot(d2, d2), b = dot(d1, d2);
  const double c = dot(d1, r), f = dot(d2, r);
  const double denom = a * e - b * b;  // |d1 x d2|^2
  if (!(denom > 1e-8 * a * e)) return false;
  const double s = (b * f - c * e) / denom;
  const double t = (a * f - b * c) / denom;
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

void pair_force(const PairInput& in, double k, double zeta, double mu, double v_eps, PairForce& out) {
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
