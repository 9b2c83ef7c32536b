#pragma once
// Total-Lagrangian St. Venant-Kirchhoff membrane (plane stress) with deal.II: the finite-element
// reference for springmass::Membrane (issue #6). Public header without deal.II (pimpl): the
// deal.II code is confined to membrane_fe.cpp. Derivation of forces and tangent:
// papers/fem_reference.md.
//
// Model, per linear triangle (P1, one quadrature point; exact for constant-strain cells), written
// in an orthonormal frame (e1, e2) of the REFERENCE cell (e1 along the cell's edge 0, as the
// spring-mass elements):
//   g_a = (grad N_a . e1, grad N_a . e2)   2D shape gradient of vertex a (from deal.II FEValues)
//   F = sum_a x_a (x) g_a                  3x2 deformation gradient (reference plane -> space)
//   E = (F^T F - I) / 2                    Green-Lagrange strain, Voigt e = (E11, E22, 2 E12)
//   S = D e (StVK, D = plane-stress matrix of Eq 3) or the tension-field law of papers/physics.md §1
//   W = V w(e),  f_a = -V F S g_a,  V = A t          (fem_reference.md Eq FE-1..FE-3)
//   K_ab = -df_a/dx_b = V (B_a^T C B_b + (g_a . S g_b) I_3)   (Eq FE-4), C = dS/de
// With Wrinkling::none this is the same discrete model as the Green-strain edge-spring membrane
// (springmass::Membrane, StrainMeasure::green): the edge-spring form is the P1 StVK membrane
// written in edge strains. With Wrinkling::tension_field the stress is springmass's element
// kernel (mechanics/tension_field.hpp), shared so that both solvers use one wrinkling law.
//
// The Triangulation<2,3> is built directly from the geometry::Mesh (create_triangulation, one
// simplex cell per triangle in the mesh's node order): deal.II vertex i = mesh node i, cell c =
// triangle c. The DoFHandler carries FESystem(FE_SimplexP<2,3>(1), 3) (three position
// components); a DoF-to-node map built once in the constructor lets x and f use the project's
// flat layout (node i at [3i, 3i+1, 3i+2]).

#include "geometry/mesh.hpp"
#include "mechanics/material.hpp"

#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace fem_reference {

// Receives one element matrix: nodes (3 mesh node indices) and K (9x9 row-major, row/column
// 3a + i = node a, component i) [N/m].
using ElementMatrixSink = std::function<void(const std::array<int, 3>& nodes, const double* K)>;

class MembraneFE {
 public:
  // Throws std::invalid_argument for an invalid material (mechanics::validate), a mesh without
  // triangles, an out-of-range node index, a node used by no triangle before a used one (nodes
  // after every used one are allowed: cable nodes, with mass 0 here) or a degenerate triangle;
  // std::runtime_error if deal.II rejects the mesh (message includes deal.II's report).
  MembraneFE(const geometry::Mesh& reference, const mechanics::Material& material,
             mechanics::Wrinkling wrinkling = mechanics::Wrinkling::none);
  // A multi-part membrane: each cell with its part's material (model.element_part), the model's
  // wrinkling law (its strain measure is not read: the FE model is the Green-strain membrane).
  MembraneFE(const geometry::Mesh& reference, const mechanics::MembraneModel& model);
  ~MembraneFE();
  MembraneFE(MembraneFE&&) noexcept;
  MembraneFE& operator=(MembraneFE&&) noexcept;
  MembraneFE(const MembraneFE&) = delete;
  MembraneFE& operator=(const MembraneFE&) = delete;

  // f += F_int(x); x, f: #nodes*3 [m], [N] in the mesh's node order. No allocation.
  void add_internal_forces(const double* x, double* f) const;
  // Total strain energy [J] at x (#nodes*3 [m]).
  double strain_energy(const double* x) const;
  // Consistent tangent K = -dF_int/dx at x, element by element (Eq FE-4) [N/m]. For the
  // tension field the material part C = dS/de is a central difference of the stress kernel
  // (the law is piecewise smooth); for StVK it is D.
  // slack_fraction > 0 adds slack_fraction * D to C in wrinkled and slack elements: a tangent
  // regularisation for Newton (the forces are unchanged, so the equilibrium is the same).
  void element_tangents(const double* x, const ElementMatrixSink& sink, double slack_fraction = 0) const;
  // Geometric stiffness of an isotropic membrane tension N0 [N/m] (S = (N0/t) I) at the
  // reference: A N0 (g_a . g_b) I_3 per element [N/m] (StaticSolver::prestressed_start).
  void isotropic_tension_tangents(double N0, const ElementMatrixSink& sink) const;
  // Per element: 2nd Piola-Kirchhoff stress (S11, S22, S12) [Pa] in the element frame and the
  // wrinkle state (0 taut, 1 wrinkled, 2 slack) at x.
  std::array<double, 3> element_stress(const double* x, int cell, int* state = nullptr) const;
  // Per element: Green-Lagrange strain (E11, E22, 2 E12) [-] in the element frame at x.
  std::array<double, 3> element_strain(const double* x, int cell) const;
  // Element frame (e1, e2) of the reference cell, 3D unit vectors.
  std::array<geometry::Vec3, 2> element_frame(int cell) const;

  // Row-sum lumped P1 mass m_i = sum_j integral rho t N_i N_j dA = rho t sum_{k ni i} A_k / 3 [kg],
  // #nodes, assembled with deal.II FEValues (consistent local mass matrix, then row sums).
  const std::vector<double>& lumped_masses() const;
  // Element eigenvalue bound dt = 2 / max_e omega_e of the unstressed, small-strain membrane with
  // the row-sum mass (same rule as springmass::stable_time_step, with this model's mass) [s].
  double stable_time_step() const;

  mechanics::Wrinkling wrinkling() const;
  const mechanics::Material& material() const;  // part 0's
  const mechanics::MembraneModel& model() const;
  int num_nodes() const;
  int num_cells() const;
  // Global DoF g of the DoFHandler -> flat index 3*node + component into x and f (n_dofs =
  // 3*#used nodes entries, a permutation of 0 .. 3*#used nodes-1; the unused trailing nodes have no DoF).
  const std::vector<int>& dof_to_flat_index() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fem_reference
