#include "fem_reference/pressure_load.hpp"

#include <stdexcept>

namespace fem_reference {

namespace {

struct Face {
  const double* x[3];
  explicit Face(const std::array<int, 3>& t, const double* X) {
    for (int a = 0; a < 3; ++a) x[a] = X + 3 * t[a];
  }
  // n2 = (x1 - x0) x (x2 - x0), twice the area vector [m^2]
  void doubled_area_vector(double n[3]) const {
    const double u[3] = {x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]};
    const double v[3] = {x[2][0] - x[0][0], x[2][1] - x[0][1], x[2][2] - x[0][2]};
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
  }
};

}  // namespace

void PressureLoad::add_forces(double p, const double* x, double* f) const {
  for (const auto& t : triangles_) {
    double n[3];
    Face(t, x).doubled_area_vector(n);
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 3; ++i) f[3 * t[a] + i] += p * n[i] / 6;  // Eq FE-5
  }
  for (const auto& ring : lids_) geometry::add_lid_volume_gradient(ring, p, x, f);
}

void PressureLoad::element_tangents(double p, const double* x, const ElementMatrixSink& sink) const {
  if (!lids_.empty()) throw std::logic_error("PressureLoad::element_tangents: no tangent for lids (explicit solver only)");
  double K[81];
  for (const auto& t : triangles_) {
    const Face face(t, x);
    for (int b = 0; b < 3; ++b) {
      // dn2/dx_b = [x_{b+2} - x_{b+1}]_x (Eq FE-6); K = -p/6 dn2/dx_b for every row node a
      const double* xp = face.x[(b + 1) % 3];
      const double* xq = face.x[(b + 2) % 3];
      const double w[3] = {xq[0] - xp[0], xq[1] - xp[1], xq[2] - xp[2]};
      const double cross[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
      for (int a = 0; a < 3; ++a)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) K[(3 * a + i) * 9 + 3 * b + j] = -p / 6 * cross[i][j];
    }
    sink(t, K);
  }
}

double PressureLoad::volume(const double* x) const {
  double v = 0;
  for (const auto& t : triangles_) {
    const Face f(t, x);
    v += f.x[0][0] * (f.x[1][1] * f.x[2][2] - f.x[1][2] * f.x[2][1]) +
         f.x[0][1] * (f.x[1][2] * f.x[2][0] - f.x[1][0] * f.x[2][2]) +
         f.x[0][2] * (f.x[1][0] * f.x[2][1] - f.x[1][1] * f.x[2][0]);
  }
  v /= 6;
  for (const auto& ring : lids_) v += geometry::lid_volume(ring, x);
  return v;
}

}  // namespace fem_reference
