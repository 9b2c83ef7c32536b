#pragma once
// The "improved" spring-mass membrane (papers/physics.md §1, Eq 2-3): three edge springs per triangle
// whose tensions are those of a constant-strain triangle written in edge form,
//   T = V B^T D B delta,  B = A^{-1} diag(1/L_k),   (Eq 2, linear measure)
//   T_k = V (l_k / L_k^2) [A^{-T} S]_k,  S = D A^{-1} e,  e_k = (l_k^2 - L_k^2)/(2 L_k^2)   (Green)
// Forces depend on current edge lengths only, so the model is exactly rotation invariant.
// Precompute/evaluate split: the constructor turns the reference mesh into per-element constants;
// the evaluation kernels are allocation-free loops over plain arrays.

#include "geometry/mesh.hpp"
#include "mechanics/material.hpp"
#include "mechanics/parallel.hpp"
#include "mechanics/tension_field.hpp"

#include <array>
#include <vector>

namespace springmass {

// Per-element data read by the force kernel every step (88 bytes).
struct ElementHot {
  std::array<int, 3> nodes;   // n0 n1 n2; edge k joins nodes k and (k+1)%3
  int part = 0;               // index into MembraneModel::parts (its material)
  std::array<double, 3> rest; // L_k [m] (linear) or L_k^2 [m^2] (green)
  std::array<double, 6> k;    // symmetric 3x3 edge stiffness (11 22 33 12 13 23), see .cpp
};

// Per-element data for strain recovery, wrinkling and output.
struct ElementFrame {
  std::array<double, 9> a_inv;  // A^{-1} (row-major), A_k = (cos^2, sin^2, sin cos) of edge k
  std::array<double, 3> rest_length;  // L_k [m]
  double area = 0;                    // A_e [m^2]
  double volume = 0;                  // V = A_e t [m^3]
  std::array<double, 3> e1, e2;       // orthonormal in-plane reference frame (e1 along edge 0)
  // Reciprocals for the tension-field kernel (divisions out of the element loop):
  std::array<double, 3> half_inv_rest_sq;   // 1 / (2 L_k^2) [1/m^2]
  std::array<double, 3> inv_rest;           // 1 / L_k [1/m]
  std::array<double, 3> volume_inv_rest_sq;  // V / L_k^2 [m]
  std::array<double, 3> volume_inv_rest;    // V / L_k [m^2]
};

// State of one element at a configuration, in its local reference frame.
struct ElementState {
  std::array<double, 3> strain{};  // (e_x, e_y, gamma_xy) [-]: Green-Lagrange or small strain
  std::array<double, 3> stress{};  // (S_x, S_y, S_xy) [Pa]: 2nd Piola-Kirchhoff (green) / stress
  mechanics::WrinkleState state = mechanics::WrinkleState::taut;
  double energy = 0;               // strain energy of the element [J]
};

class Membrane {
 public:
  Membrane(const geometry::Mesh& reference, const mechanics::MembraneModel& model);

  // f += F_int(x); x, f: #nodes*3 [m], [N]. No allocation. On mechanics::threads() threads, the
  // same result for any count (coloured blocks; the element order within a block).
  void add_internal_forces(const double* x, double* f) const;
  // Total strain energy [J] at x.
  double strain_energy(const double* x) const;
  ElementState element_state(const double* x, int e) const;

  const mechanics::MembraneModel& model() const { return model_; }
  const std::vector<ElementHot>& hot() const { return hot_; }
  const std::vector<ElementFrame>& frames() const { return frames_; }
  int num_elements() const { return static_cast<int>(hot_.size()); }

 private:
  // The elements [begin, end) (one block of schedule_).
  template <mechanics::StrainMeasure S>
  void add_forces_elastic(const double* x, double* f, int begin, int end) const;
  template <mechanics::StrainMeasure S, bool OnePart>
  void add_forces_tension_field(const double* x, double* f, int begin, int end) const;

  mechanics::MembraneModel model_;
  std::vector<mechanics::PlaneStress> d_;  // per part
  std::vector<double> youngs_;              // per part: E [Pa] (the wrinkled uniaxial stress E e_1)
  std::vector<ElementHot> hot_;
  std::vector<ElementFrame> frames_;
  mechanics::ScatterSchedule schedule_;     // coloured element blocks (mechanics/parallel.hpp)
};

// A local in-plane symmetric tensor (v_x, v_y, v_xy) of an element as a 3x3 tensor in global
// reference coordinates. engineering_shear: v_xy is gamma_xy (strains), else the tensor component.
std::array<double, 9> local_to_global(const ElementFrame& frame, const std::array<double, 3>& v,
                                      bool engineering_shear);

// Lumped nodal masses, the corrected Eq 1: m_i = rho t sum_k (alpha_ik / pi) A_k [kg], #nodes.
std::vector<double> lumped_masses(const geometry::Mesh& mesh, double mass_per_area);
// The same with each element's own rho t (model.element_material(e)) [kg], #nodes.
std::vector<double> lumped_masses(const geometry::Mesh& mesh, const mechanics::MembraneModel& model);

// The stable time step bound used by the solver [s]: dt = 2 / max_e omega_e, the element
// eigenvalue bound of the lumped-mass, small-strain membrane (provably stable; papers/derivations.md).
// papers/physics.md states l_min / c_L; on meshes with right-angled or obtuse triangles that estimate is
// not safe (the unit tests show a structured right-triangle grid blowing up at 0.9 l_min/c_L).
double stable_time_step(const geometry::Mesh& mesh, const mechanics::Material& material);
// The same bound at a strained state `current` (#nodes positions [m]; e.g. the folded start): each
// element's frequency is scaled by sqrt(1 + 3 max(E_1, 0)), E_1 its largest principal Green strain
// (the tangent of a stretched St. Venant-Kirchhoff bar, papers/derivations.md §3c).
double stable_time_step(const geometry::Mesh& mesh, const mechanics::Material& material,
                        const std::vector<geometry::Vec3>& current);
// The bound of a multi-part membrane: each element with its own material (the elements' bounds
// are independent, so the bound is their minimum) [s].
double stable_time_step(const geometry::Mesh& mesh, const mechanics::MembraneModel& model,
                        const std::vector<geometry::Vec3>& current);
// l_min / c_L [s] (papers/physics.md §1 "Stability"), reported beside the bound.
double characteristic_time_step(const geometry::Mesh& mesh, const mechanics::Material& material);
// min over elements of (shortest edge) / c_L of the element's part [s].
double characteristic_time_step(const geometry::Mesh& mesh, const mechanics::MembraneModel& model);

}  // namespace springmass
