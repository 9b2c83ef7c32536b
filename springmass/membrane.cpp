#include "springmass/membrane.hpp"

#include "mechanics/parallel.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <string>

namespace springmass {

namespace {

using Mat3 = Eigen::Matrix3d;

inline void sub(const double* a, const double* b, double* r) {
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}
inline double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Symmetric 3x3 stored as (11 22 33 12 13 23) times a 3-vector.
inline void sym_mul(const std::array<double, 6>& k, const double* v, double* r) {
  r[0] = k[0] * v[0] + k[3] * v[1] + k[4] * v[2];
  r[1] = k[3] * v[0] + k[1] * v[1] + k[5] * v[2];
  r[2] = k[4] * v[0] + k[5] * v[1] + k[2] * v[2];
}

// Current edge vectors d_k = x_{k+1} - x_k of a triangle; x: #nodes*3 [m].
inline void edge_vectors(const std::array<int, 3>& n, const double* x, double (*d)[3]) {
  const double* x0 = x + 3 * n[0];
  const double* x1 = x + 3 * n[1];
  const double* x2 = x + 3 * n[2];
  sub(x1, x0, d[0]);
  sub(x2, x1, d[1]);
  sub(x0, x2, d[2]);
}

// Scatter the three edge forces c_k d_k (edge k from node k to node k+1) to the nodes.
inline void scatter(const std::array<int, 3>& n, const double* c, const double (*d)[3], double* f) {
  for (int a = 0; a < 3; ++a) {
    const int prev = (a + 2) % 3;  // edge ending at node a
    double* fa = f + 3 * n[a];
    fa[0] += c[a] * d[a][0] - c[prev] * d[prev][0];
    fa[1] += c[a] * d[a][1] - c[prev] * d[prev][1];
    fa[2] += c[a] * d[a][2] - c[prev] * d[prev][2];
  }
}

// Reference geometry of one triangle in its own plane (Eq 2-3 ingredients).
struct TriangleGeometry {
  Mat3 a_inv;                  // A^{-1}, rows of A = (cos^2, sin^2, sin cos) of edge k
  std::array<double, 3> L;     // rest lengths [m]
  std::array<geometry::Vec3, 3> edge_dir;  // unit edge vectors in 3D (edge k: node k -> k+1)
  std::array<double, 3> angle; // interior angle at node k [rad]
  double area = 0;             // [m^2]
  geometry::Vec3 e1, e2;       // in-plane orthonormal frame, e1 along edge 0
};

TriangleGeometry triangle_geometry(const geometry::Vec3& X0, const geometry::Vec3& X1, const geometry::Vec3& X2,
                                   int index) {
  TriangleGeometry g;
  const geometry::Vec3 a = X1 - X0, b = X2 - X0, cr = a.cross(b);
  g.area = 0.5 * cr.norm();
  if (!(g.area > 1e-14 * a.squaredNorm()))
    throw std::invalid_argument("mesh: triangle " + std::to_string(index) + " is degenerate");
  g.e1 = a.normalized();
  g.e2 = cr.normalized().cross(g.e1);
  const double p[3][2] = {{0, 0}, {a.norm(), 0}, {b.dot(g.e1), b.dot(g.e2)}};
  const geometry::Vec3* X[3] = {&X0, &X1, &X2};
  Mat3 A;
  for (int k = 0; k < 3; ++k) {
    const double dx = p[(k + 1) % 3][0] - p[k][0], dy = p[(k + 1) % 3][1] - p[k][1];
    g.L[k] = std::hypot(dx, dy);
    const double c = dx / g.L[k], s = dy / g.L[k];
    A.row(k) << c * c, s * s, s * c;  // e_k = A_k . (eps_x, eps_y, gamma_xy), Eq 2-3
    g.edge_dir[k] = (*X[(k + 1) % 3] - *X[k]) / g.L[k];
  }
  for (int k = 0; k < 3; ++k) {
    const geometry::Vec3 u = *X[(k + 1) % 3] - *X[k], v = *X[(k + 2) % 3] - *X[k];
    g.angle[k] = std::atan2(u.cross(v).norm(), u.dot(v));
  }
  g.a_inv = A.inverse();
  return g;
}

Mat3 plane_stress_matrix(const mechanics::PlaneStress& d) {
  Mat3 D;
  D << d.d11, d.d12, 0, d.d12, d.d11, 0, 0, 0, d.d33;
  return D;
}

// Small-strain edge stiffness K = V diag(1/L) A^{-T} D A^{-1} diag(1/L) (Eq 2: T = K delta).
Mat3 linear_edge_stiffness(const TriangleGeometry& g, const Mat3& D, double thickness) {
  const Mat3 M = g.a_inv.transpose() * D * g.a_inv;
  Mat3 K;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) K(i, j) = g.area * thickness * M(i, j) / (g.L[i] * g.L[j]);
  return K;
}

}  // namespace

Membrane::Membrane(const geometry::Mesh& mesh, const mechanics::MembraneModel& model) : model_(model) {
  mechanics::validate(model, mesh.num_triangles());
  std::vector<Mat3> D;
  for (int k = 0; k < model.num_parts(); ++k) {
    d_.push_back(mechanics::plane_stress(model.part_material(k)));
    youngs_.push_back(model.part_material(k).youngs_modulus);
    D.push_back(plane_stress_matrix(d_.back()));
  }
  hot_.resize(mesh.triangles.size());
  frames_.resize(mesh.triangles.size());
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    const auto& tri = mesh.triangles[e];
    const int part = model.part_of(static_cast<int>(e));
    const double t = model.part_material(part).thickness;
    const TriangleGeometry g =
        triangle_geometry(mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]], int(e));
    const Mat3 Klin = linear_edge_stiffness(g, D[part], t);
    Mat3 K;  // linear: T = K delta; green: c = T/l = K s with s = l^2 - L^2, K = Klin / (2 L_i L_j)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        K(i, j) = model.strain == mechanics::StrainMeasure::linear ? Klin(i, j) : 0.5 * Klin(i, j) / (g.L[i] * g.L[j]);
    ElementHot& h = hot_[e];
    h.nodes = tri;
    h.part = part;
    for (int k = 0; k < 3; ++k) h.rest[k] = model.strain == mechanics::StrainMeasure::linear ? g.L[k] : g.L[k] * g.L[k];
    h.k = {K(0, 0), K(1, 1), K(2, 2), K(0, 1), K(0, 2), K(1, 2)};
    ElementFrame& fr = frames_[e];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) fr.a_inv[3 * i + j] = g.a_inv(i, j);
    fr.rest_length = g.L;
    for (int k = 0; k < 3; ++k) {
      fr.half_inv_rest_sq[k] = 0.5 / (g.L[k] * g.L[k]);
      fr.inv_rest[k] = 1 / g.L[k];
    }
    fr.area = g.area;
    fr.volume = g.area * t;
    for (int k = 0; k < 3; ++k) {
      fr.volume_inv_rest_sq[k] = fr.volume / (g.L[k] * g.L[k]);
      fr.volume_inv_rest[k] = fr.volume / g.L[k];
    }
    fr.e1 = {g.e1.x(), g.e1.y(), g.e1.z()};
    fr.e2 = {g.e2.x(), g.e2.y(), g.e2.z()};
  }
  schedule_ = mechanics::make_scatter_schedule(mesh.triangles);
}

// Elastic path: c_k = T_k / l_k from the precomputed edge stiffness (Green: no square root).
template <mechanics::StrainMeasure S>
void Membrane::add_forces_elastic(const double* x, double* f, int begin, int end) const {
  const ElementHot* hot = hot_.data();
  for (int el = begin; el < end; ++el) {
    const ElementHot& h = hot[el];
    double d[3][3];
    edge_vectors(h.nodes, x, d);
    double e[3], c[3];
    if constexpr (S == mechanics::StrainMeasure::green) {
      for (int k = 0; k < 3; ++k) e[k] = dot(d[k], d[k]) - h.rest[k];  // l^2 - L^2
      sym_mul(h.k, e, c);                                               // c_k = [K s]_k
    } else {
      double l[3], T[3];
      for (int k = 0; k < 3; ++k) {
        l[k] = std::sqrt(dot(d[k], d[k]));
        e[k] = l[k] - h.rest[k];  // delta_k
      }
      sym_mul(h.k, e, T);  // Eq 2: T = V B^T D B delta
      for (int k = 0; k < 3; ++k) c[k] = T[k] / l[k];
    }
    scatter(h.nodes, c, d, f);
  }
}

// Tension-field path: strain recovery E = A^{-1} e, stress from the wrinkling law, then
// T_k = V (de_k/dl_k) [A^{-T} S]_k.
// One part (every element the same law): the law's constants are locals, not reloaded per
// element (f may alias them as far as the compiler knows); several parts: indexed by h.part.
template <mechanics::StrainMeasure S, bool OnePart>
void Membrane::add_forces_tension_field(const double* x, double* f, int begin, int end) const {
  const mechanics::PlaneStress d0 = d_[0];
  const double e0 = youngs_[0];
  for (int el = begin; el < end; ++el) {
    const ElementHot& h = hot_[el];
    const ElementFrame& fr = frames_[el];
    double d[3][3];
    edge_vectors(h.nodes, x, d);
    double q[3], l[3], e[3];
    for (int k = 0; k < 3; ++k) {
      q[k] = dot(d[k], d[k]);
      if constexpr (S == mechanics::StrainMeasure::green) {
        e[k] = q[k] * fr.half_inv_rest_sq[k] - 0.5;  // (l^2 - L^2) / (2 L^2)
      } else {
        l[k] = std::sqrt(q[k]);
        e[k] = l[k] * fr.inv_rest[k] - 1;  // (l - L) / L
      }
    }
    const auto& ai = fr.a_inv;
    double strain[3], stress[3];
    for (int i = 0; i < 3; ++i) strain[i] = ai[3 * i] * e[0] + ai[3 * i + 1] * e[1] + ai[3 * i + 2] * e[2];
    if constexpr (OnePart)
      mechanics::tension_field_stress(strain, d0, e0, stress);
    else
      mechanics::tension_field_stress(strain, d_[h.part], youngs_[h.part], stress);
    double c[3];
    for (int k = 0; k < 3; ++k) {
      const double qk = ai[k] * stress[0] + ai[3 + k] * stress[1] + ai[6 + k] * stress[2];  // A^{-T} S
      if constexpr (S == mechanics::StrainMeasure::green) {
        c[k] = fr.volume_inv_rest_sq[k] * qk;  // V qk / L^2
      } else {
        c[k] = fr.volume_inv_rest[k] * qk / l[k];  // V qk / (L l)
      }
    }
    scatter(h.nodes, c, d, f);
  }
}

// The blocks of the coloured schedule (mechanics/parallel.hpp): the same sums for any thread count.
void Membrane::add_internal_forces(const double* x, double* f) const {
  using mechanics::StrainMeasure;
  const bool green = model_.strain == StrainMeasure::green;
  if (model_.wrinkling == mechanics::Wrinkling::none) {
    if (green)
      schedule_.run([&](int b, int e) { add_forces_elastic<StrainMeasure::green>(x, f, b, e); });
    else
      schedule_.run([&](int b, int e) { add_forces_elastic<StrainMeasure::linear>(x, f, b, e); });
  } else {
    const bool one = d_.size() == 1;
    if (green && one)
      schedule_.run([&](int b, int e) { add_forces_tension_field<StrainMeasure::green, true>(x, f, b, e); });
    else if (green)
      schedule_.run([&](int b, int e) { add_forces_tension_field<StrainMeasure::green, false>(x, f, b, e); });
    else if (one)
      schedule_.run([&](int b, int e) { add_forces_tension_field<StrainMeasure::linear, true>(x, f, b, e); });
    else
      schedule_.run([&](int b, int e) { add_forces_tension_field<StrainMeasure::linear, false>(x, f, b, e); });
  }
}

ElementState Membrane::element_state(const double* x, int el) const {
  const ElementHot& h = hot_[el];
  const ElementFrame& fr = frames_[el];
  double e[3];
  for (int k = 0; k < 3; ++k) {
    const double* xa = x + 3 * h.nodes[k];
    const double* xb = x + 3 * h.nodes[(k + 1) % 3];
    double d[3];
    sub(xb, xa, d);
    const double q = dot(d, d), L = fr.rest_length[k];
    e[k] = model_.strain == mechanics::StrainMeasure::green ? (q - L * L) / (2 * L * L) : (std::sqrt(q) - L) / L;
  }
  ElementState s;
  const auto& ai = fr.a_inv;
  for (int i = 0; i < 3; ++i) s.strain[i] = ai[3 * i] * e[0] + ai[3 * i + 1] * e[1] + ai[3 * i + 2] * e[2];
  double w = 0;
  if (model_.wrinkling == mechanics::Wrinkling::tension_field) {
    s.state = mechanics::tension_field_stress(s.strain.data(), d_[h.part], youngs_[h.part], s.stress.data(), &w);
  } else {
    const double ex = s.strain[0], ey = s.strain[1], g = s.strain[2];
    const mechanics::PlaneStress& d = d_[h.part];
    s.stress = {d.d11 * ex + d.d12 * ey, d.d12 * ex + d.d11 * ey, d.d33 * g};
    w = 0.5 * (s.stress[0] * ex + s.stress[1] * ey + s.stress[2] * g);
    s.state = mechanics::WrinkleState::taut;
  }
  s.energy = w * fr.volume;
  return s;
}

// Summed in fixed blocks (mechanics::blocked_sum): the same value for any thread count.
double Membrane::strain_energy(const double* x) const {
  return mechanics::blocked_sum<double>(num_elements(), mechanics::kBlock, [&](long b, long e) {
    double u = 0;
    for (long el = b; el < e; ++el) u += element_state(x, static_cast<int>(el)).energy;
    return u;
  });
}

std::array<double, 9> local_to_global(const ElementFrame& fr, const std::array<double, 3>& v,
                                      bool engineering_shear) {
  return geometry::in_plane_to_global(fr.e1, fr.e2, v, engineering_shear);
}

namespace {

// Corrected Eq 1 with element e's mass per area rho_t(e) [kg/m^2].
template <class MassPerArea>
std::vector<double> lumped_masses_of(const geometry::Mesh& mesh, MassPerArea rho_t) {
  std::vector<double> m(mesh.positions.size(), 0.0);
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    const auto& tri = mesh.triangles[e];
    const TriangleGeometry g =
        triangle_geometry(mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]], int(e));
    const double mass_per_area = rho_t(static_cast<int>(e));
    for (int a = 0; a < 3; ++a) m[tri[a]] += mass_per_area * g.area * g.angle[a] / M_PI;  // corrected Eq 1
  }
  return m;
}

}  // namespace

std::vector<double> lumped_masses(const geometry::Mesh& mesh, double mass_per_area) {
  return lumped_masses_of(mesh, [mass_per_area](int) { return mass_per_area; });
}

std::vector<double> lumped_masses(const geometry::Mesh& mesh, const mechanics::MembraneModel& model) {
  return lumped_masses_of(mesh, [&model](int e) {
    const mechanics::Material& m = model.element_material(e);
    return m.density * m.thickness;
  });
}

double characteristic_time_step(const geometry::Mesh& mesh, const mechanics::Material& material) {
  return geometry::min_edge_length(mesh) / mechanics::dilatational_wave_speed(material);
}

double characteristic_time_step(const geometry::Mesh& mesh, const mechanics::MembraneModel& model) {
  if (model.parts.empty()) return characteristic_time_step(mesh, model.material);
  double dt = INFINITY;
  for (int e = 0; e < mesh.num_triangles(); ++e) {
    const auto& t = mesh.triangles[e];
    double l = INFINITY;
    for (int k = 0; k < 3; ++k) l = std::min(l, (mesh.positions[t[(k + 1) % 3]] - mesh.positions[t[k]]).norm());
    dt = std::min(dt, l / mechanics::dilatational_wave_speed(model.element_material(e)));
  }
  return dt;
}

// Element eigenvalue bound (papers/derivations.md §3): with the lumped mass split into element
// shares M_e, u^T K u / u^T M u <= max_e lambda_max(M_e^{-1} K_e), so dt = 2 / max_e omega_e is
// stable for the linearised unstressed membrane. The non-zero eigenvalues of M_e^{-1} J^T K J
// (J: nodal displacements -> edge elongations) are those of the 3x3 product K (J M_e^{-1} J^T).
double stable_time_step(const geometry::Mesh& mesh, const mechanics::Material& material) {
  return stable_time_step(mesh, material, mesh.positions);
}

// At a strained state the tangent stiffness of an element is larger than at rest. For a bar of
// St. Venant-Kirchhoff material stretched to lambda, d(first Piola stress)/d(lambda) =
// E (3 lambda^2 - 1)/2 = E (1 + 3 E_G) with E_G = (lambda^2 - 1)/2 the Green strain (material and
// geometric stiffness together); the element's omega_e is scaled by sqrt(1 + 3 max(E_1, 0)), E_1
// its largest principal Green strain (papers/derivations.md §3c). A folded membrane starts with
// fold zones strained by ~10-20 %: without this factor dt = 0.9 x the rest-state bound lets the
// energy of those elements grow (the one-fold tube: balance error 4e-3 J vs 4e-5 J at half the step).
double stable_time_step(const geometry::Mesh& mesh, const mechanics::Material& material,
                        const std::vector<geometry::Vec3>& current) {
  mechanics::MembraneModel model;
  model.material = material;
  return stable_time_step(mesh, model, current);
}

double stable_time_step(const geometry::Mesh& mesh, const mechanics::MembraneModel& model,
                        const std::vector<geometry::Vec3>& current) {
  mechanics::validate(model, mesh.num_triangles());
  if (current.size() != mesh.positions.size())
    throw std::invalid_argument("stable_time_step: current state has a different node count than the mesh");
  std::vector<Mat3> D;
  for (int k = 0; k < model.num_parts(); ++k) D.push_back(plane_stress_matrix(mechanics::plane_stress(model.part_material(k))));
  double omega_max = 0;
  for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
    const auto& tri = mesh.triangles[e];
    const int part = model.part_of(static_cast<int>(e));
    const mechanics::Material& material = model.part_material(part);
    const double rho_t = material.density * material.thickness;
    const TriangleGeometry g =
        triangle_geometry(mesh.positions[tri[0]], mesh.positions[tri[1]], mesh.positions[tri[2]], int(e));
    const Mat3 K = linear_edge_stiffness(g, D[part], material.thickness);
    double inv_m[3];
    for (int a = 0; a < 3; ++a) inv_m[a] = 1.0 / (rho_t * g.area * g.angle[a] / M_PI);
    Mat3 G;
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) {
        double v = 0;  // sum over nodes n of (d delta_k / d u_n) . (d delta_l / d u_n) / m_n
        for (int n = 0; n < 3; ++n) {
          const double sk = n == (k + 1) % 3 ? 1.0 : (n == k ? -1.0 : 0.0);
          const double sl = n == (l + 1) % 3 ? 1.0 : (n == l ? -1.0 : 0.0);
          v += sk * sl * inv_m[n];
        }
        G(k, l) = v * g.edge_dir[k].dot(g.edge_dir[l]);
      }
    geometry::Vec3 edge_strain;  // e_k = (l_k^2 - L_k^2) / (2 L_k^2)
    for (int k = 0; k < 3; ++k) {
      const double l = (current[tri[(k + 1) % 3]] - current[tri[k]]).norm();
      edge_strain[k] = (l * l - g.L[k] * g.L[k]) / (2 * g.L[k] * g.L[k]);
    }
    const geometry::Vec3 E = g.a_inv * edge_strain;  // (E_x, E_y, gamma_xy)
    const double e1 = 0.5 * (E[0] + E[1]) + std::hypot(0.5 * (E[0] - E[1]), 0.5 * E[2]);
    const double lambda = (K * G).eigenvalues().real().maxCoeff() * (1 + 3 * std::max(e1, 0.0));
    omega_max = std::max(omega_max, std::sqrt(lambda));
  }
  return 2.0 / omega_max;
}

}  // namespace springmass
