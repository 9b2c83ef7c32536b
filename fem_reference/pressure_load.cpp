#include "fem_reference/pressure_load.hpp"

#include <stdexcept>

namespace fem_reference {

namespace {

struct Face {
  const double* x[3];
  explicit Face(const std::array<int, 3>& t, const double* X) {
    for (int a = 0; a < 3; ++a) x[a] = X + 3 * t[a];
  }
};

}  // namespace

void PressureLoad::add_forces(double p, const double* x, double* f) const {
  mechanics::add_pressure_forces(surface_.triangles, schedule_, p, x, f);  // Eq FE-5
  mechanics::add_lid_pressure_forces(surface_.lids, p, x, f);
}

void PressureLoad::element_tangents(double p, const double* x, const ElementMatrixSink& sink) const {
  if (!surface_.lids.empty()) throw std::logic_error("PressureLoad::element_tangents: no tangent for lids (explicit solver only)");
  double K[81];
  for (const auto& t : surface_.triangles) {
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

double PressureLoad::volume(const double* x) const { return mechanics::enclosed_volume(surface_, x); }

}  // namespace fem_reference
