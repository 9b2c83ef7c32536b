#include "springmass/pressure.hpp"

#include "geometry/mesh.hpp"

namespace springmass {

void add_pressure_forces(const std::vector<std::array<int, 3>>& triangles, double p_gauge,
                         const double* x, double* f) {
  const double s = p_gauge / 6.0;  // (p/3) * (1/2)|cross| per node
  for (const auto& t : triangles) {
    const double* x0 = x + 3 * t[0];
    const double* x1 = x + 3 * t[1];
    const double* x2 = x + 3 * t[2];
    const double a0 = x1[0] - x0[0], a1 = x1[1] - x0[1], a2 = x1[2] - x0[2];
    const double b0 = x2[0] - x0[0], b1 = x2[1] - x0[1], b2 = x2[2] - x0[2];
    const double n0 = s * (a1 * b2 - a2 * b1), n1 = s * (a2 * b0 - a0 * b2), n2 = s * (a0 * b1 - a1 * b0);
    for (int k = 0; k < 3; ++k) {
      double* fk = f + 3 * t[k];
      fk[0] += n0;
      fk[1] += n1;
      fk[2] += n2;
    }
  }
}

double enclosed_volume(const std::vector<std::array<int, 3>>& triangles, const double* x) {
  double v = 0;
  for (const auto& t : triangles) {
    const double* a = x + 3 * t[0];
    const double* b = x + 3 * t[1];
    const double* c = x + 3 * t[2];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6.0;
}

void add_lid_pressure_forces(const std::vector<std::vector<int>>& lids, double p_gauge, const double* x, double* f) {
  const double s = p_gauge / 6.0;
  for (const auto& ring : lids) {
    const std::size_t n = ring.size();
    double c[3] = {0, 0, 0};
    for (int i : ring)
      for (int d = 0; d < 3; ++d) c[d] += x[3 * i + d] / static_cast<double>(n);
    double fc[3] = {0, 0, 0};  // force on the centroid, handed to the ring
    for (std::size_t k = 0; k < n; ++k) {
      const double* xa = x + 3 * ring[k];
      const double* xb = x + 3 * ring[(k + 1) % n];
      const double a0 = xa[0] - c[0], a1 = xa[1] - c[1], a2 = xa[2] - c[2];
      const double b0 = xb[0] - c[0], b1 = xb[1] - c[1], b2 = xb[2] - c[2];
      const double n0 = s * (a1 * b2 - a2 * b1), n1 = s * (a2 * b0 - a0 * b2), n2 = s * (a0 * b1 - a1 * b0);
      double* fa = f + 3 * ring[k];
      double* fb = f + 3 * ring[(k + 1) % n];
      fa[0] += n0, fa[1] += n1, fa[2] += n2;
      fb[0] += n0, fb[1] += n1, fb[2] += n2;
      fc[0] += n0, fc[1] += n1, fc[2] += n2;
    }
    for (int i : ring)
      for (int d = 0; d < 3; ++d) f[3 * i + d] += fc[d] / static_cast<double>(n);
  }
}

double enclosed_volume(const std::vector<std::array<int, 3>>& triangles, const std::vector<std::vector<int>>& lids,
                       const double* x) {
  double v = enclosed_volume(triangles, x);
  for (const auto& ring : lids) v += geometry::lid_volume(ring, x);
  return v;
}

}  // namespace springmass
