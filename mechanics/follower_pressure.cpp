#include "mechanics/follower_pressure.hpp"

#include "geometry/mesh.hpp"

namespace mechanics {

namespace {

// Triangles [begin, end).
inline void pressure_range(const std::array<int, 3>* tris, int begin, int end, double p_gauge, const double* x, double* f) {
  const double s = p_gauge / 6.0;  // (p/3) * (1/2)|cross| per node
  for (int i = begin; i < end; ++i) {
    const std::array<int, 3>& t = tris[i];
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

}  // namespace

void add_pressure_forces(const std::vector<std::array<int, 3>>& triangles, double p_gauge,
                         const double* x, double* f) {
  pressure_range(triangles.data(), 0, static_cast<int>(triangles.size()), p_gauge, x, f);
}

void add_pressure_forces(const std::vector<std::array<int, 3>>& triangles, const ScatterSchedule& schedule,
                         double p_gauge, const double* x, double* f) {
  const std::array<int, 3>* t = triangles.data();
  schedule.run([&](int b, int e) { pressure_range(t, b, e, p_gauge, x, f); });
}

void add_lid_pressure_forces(const std::vector<std::vector<int>>& lids, double p_gauge, const double* x, double* f) {
  for (const auto& ring : lids) geometry::add_lid_volume_gradient(ring, p_gauge, x, f);
}

void add_pressure_forces(const LoadSurface& surface, double p_gauge, const double* x, double* f) {
  add_pressure_forces(surface.triangles, p_gauge, x, f);
  add_lid_pressure_forces(surface.lids, p_gauge, x, f);
}

double enclosed_volume(const std::vector<std::array<int, 3>>& triangles, const double* x) {
  const std::array<int, 3>* tris = triangles.data();
  const double v = blocked_sum<double>(static_cast<long>(triangles.size()), kBlock, [&](long b, long e) {
    double s = 0;
    for (long i = b; i < e; ++i) {
      const std::array<int, 3>& t = tris[i];
      s += geometry::triangle_volume6(x + 3 * t[0], x + 3 * t[1], x + 3 * t[2]);
    }
    return s;
  });
  return v / 6.0;
}

double enclosed_volume(const std::vector<std::array<int, 3>>& triangles, const std::vector<std::vector<int>>& lids,
                       const double* x) {
  double v = enclosed_volume(triangles, x);
  for (const auto& ring : lids) v += geometry::lid_volume(ring, x);
  return v;
}

double enclosed_volume(const LoadSurface& surface, const double* x) {
  return enclosed_volume(surface.triangles, surface.lids, x);
}

}  // namespace mechanics
