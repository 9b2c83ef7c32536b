#pragma once
// Follower pressure load of the FE reference and its tangent (papers/physics.md §1 "Pressure load",
// papers/fem_reference.md Eq FE-5..FE-6). Per face (x0, x1, x2), n2 = (x1 - x0) x (x2 - x0):
//   f_a = (p - p_a) n2 / 6 on each of its three nodes  = (p - p_a) dV/dx_a, V = (1/6) sum x0.(x1 x x2)
//   df_a/dx_b = (p - p_a)/6 [x_{b+2} - x_{b+1}]_x      ([v]_x the cross-product matrix, indices mod 3)
// The forces and the volume are the shared kernel of mechanics/follower_pressure.hpp (the same
// nodal load as springmass's); the tangent, which only the Newton solver needs, is here. No deal.II.

#include "fem_reference/membrane_fe.hpp"
#include "mechanics/follower_pressure.hpp"

#include <array>
#include <vector>

namespace fem_reference {

class PressureLoad {
 public:
  // triangles: the loaded faces (node index triples, oriented: n2 points to where p pushes).
  explicit PressureLoad(std::vector<std::array<int, 3>> triangles) : surface_{std::move(triangles), {}} {}
  // With lids (geometry::Lid rings, oriented outward): their fans close the surface; their load is
  // geometry::add_lid_volume_gradient. The explicit solver uses it; element_tangents throws
  // (no lid tangent yet).
  PressureLoad(std::vector<std::array<int, 3>> triangles, std::vector<std::vector<int>> lids)
      : surface_{std::move(triangles), std::move(lids)} {}
  explicit PressureLoad(mechanics::LoadSurface surface) : surface_(std::move(surface)) {}

  // f += p_gauge * dV/dx; x, f: #nodes*3 [m], [N]; p_gauge [Pa]. On threads (coloured blocks of
  // the faces, mechanics/parallel.hpp): the same sums for any thread count.
  void add_forces(double p_gauge, const double* x, double* f) const;
  // Element matrices of K_p = -df/dx (9x9 per face, not symmetric) [N/m].
  void element_tangents(double p_gauge, const double* x, const ElementMatrixSink& sink) const;
  // Enclosed volume (1/6) sum x0.(x1 x x2) [m^3] at x.
  double volume(const double* x) const;

  const std::vector<std::array<int, 3>>& triangles() const { return surface_.triangles; }
  const mechanics::LoadSurface& surface() const { return surface_; }

 private:
  mechanics::LoadSurface surface_;
  mechanics::ScatterSchedule schedule_ = mechanics::make_scatter_schedule(surface_.triangles);  // after surface_
};

}  // namespace fem_reference
