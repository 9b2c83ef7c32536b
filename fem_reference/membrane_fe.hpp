#pragma once
// Total-Lagrangian St. Venant-Kirchhoff membrane (plane stress) with deal.II: the finite-element
// reference for springmass::Membrane (issue #6). Public header without deal.II (pimpl): the
// deal.II code is confined to membrane_fe.cpp.
//
// Model, per linear triangle (P1, one quadrature point; exact for constant-strain cells):
//   F = sum_a x_a (x) grad N_a        3x3, grad N_a the shape-function gradient on the REFERENCE
//                                     cell w.r.t. the 3D embedding (tangent to the cell), so F
//                                     acts on the tangent plane (F P = F)
//   E = (F^T F - P) / 2               Green-Lagrange strain, P = I - n n^T the tangent projector
//   S = lambda' tr(E) P + 2 mu E      plane-stress StVK 2nd Piola-Kirchhoff stress,
//                                     lambda' = 2 lambda mu / (lambda + 2 mu) = nu E / (1 - nu^2),
//                                     mu = E / (2 (1 + nu))
//   W = A t (lambda'/2 tr(E)^2 + mu E:E)          strain energy of the cell
//   f_a = -dW/dx_a = -A t (F S) grad N_a          nodal internal force
// A = reference cell area, t = thickness. This is the same discrete model as the Green-strain
// edge-spring membrane (springmass::Membrane with StrainMeasure::green, Wrinkling::none): the
// edge-spring form is the P1 StVK membrane written in edge strains.
//
// The Triangulation<2,3> is built directly from the geometry::Mesh (create_triangulation, one
// simplex cell per triangle in the mesh's node order): deal.II vertex i = mesh node i, cell c =
// triangle c. The DoFHandler carries FESystem(FE_SimplexP<2,3>(1), 3) (three position
// components); a DoF-to-node map built once in the constructor lets x and f use the project's
// flat layout (node i at [3i, 3i+1, 3i+2]).

#include "geometry/mesh.hpp"
#include "springmass/material.hpp"

#include <memory>
#include <vector>

namespace fem_reference {

class MembraneFE {
 public:
  // Throws std::invalid_argument for an invalid material (springmass::validate), a mesh without
  // triangles, an out-of-range node index, a node used by no triangle or a degenerate triangle;
  // std::runtime_error if deal.II rejects the mesh (message includes deal.II's report).
  MembraneFE(const geometry::Mesh& reference, const springmass::Material& material);
  ~MembraneFE();
  MembraneFE(MembraneFE&&) noexcept;
  MembraneFE& operator=(MembraneFE&&) noexcept;
  MembraneFE(const MembraneFE&) = delete;
  MembraneFE& operator=(const MembraneFE&) = delete;

  // f += F_int(x); x, f: #nodes*3 [m], [N] in the mesh's node order. No allocation.
  void add_internal_forces(const double* x, double* f) const;
  // Total strain energy [J] at x (#nodes*3 [m]).
  double strain_energy(const double* x) const;

  int num_nodes() const;
  int num_cells() const;
  // Global DoF g of the DoFHandler -> flat index 3*node + component into x and f (n_dofs =
  // 3*#nodes entries, a permutation of 0 .. 3*#nodes-1).
  const std::vector<int>& dof_to_flat_index() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fem_reference
