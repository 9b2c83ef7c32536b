#pragma once
// Follower pressure load and enclosed volume (papers/physics.md §1 "Pressure load"): the node force
// sum over faces (p - p_a) A_f n_f / 3 = (p - p_a) dV/dx_i on a closed surface, so the load is
// work-consistent with V = (1/6) sum x0.(x1 x x2). The one force/volume kernel of both solvers
// (springmass::Simulation, fem_reference::ExplicitSolver / PressureLoad, which adds the tangent);
// the triple product itself is geometry::triangle_volume6, shared with the mesh's compartment
// volumes, and the lid fans are geometry::lid_volume / add_lid_volume_gradient.

#include "mechanics/parallel.hpp"

#include <array>
#include <vector>

namespace mechanics {

// A loaded surface: oriented triangles (n = (x1-x0)x(x2-x0) points where p pushes, outward for a
// closed compartment) and lid rings (geometry::Lid, oriented the same way) that close it.
struct LoadSurface {
  std::vector<std::array<int, 3>> triangles;  // node index triples
  std::vector<std::vector<int>> lids;         // oriented rings
};

// f += p_gauge * (1/6) (x1-x0)x(x2-x0) on each node of each listed triangle.
// x, f: #nodes*3 [m], [N]; p_gauge [Pa]; triangles: node index triples.
void add_pressure_forces(const std::vector<std::array<int, 3>>& triangles, double p_gauge,
                         const double* x, double* f);
// The same over the coloured blocks of `schedule` (make_scatter_schedule(triangles)): threads,
// and the same sums for any thread count.
void add_pressure_forces(const std::vector<std::array<int, 3>>& triangles, const ScatterSchedule& schedule,
                         double p_gauge, const double* x, double* f);
// The lid fans' share: each ring's fan over its centroid c closes the surface;
// f += p_gauge (1/6) (x_k - c) x (x_{k+1} - c) on ring nodes k, k+1 and on c, c's share split
// equally among the ring nodes: the exact p dV/dx of the closed volume (c = mean of the ring).
void add_lid_pressure_forces(const std::vector<std::vector<int>>& lids, double p_gauge, const double* x, double* f);
// Both: f += p_gauge dV/dx of the surface [N].
void add_pressure_forces(const LoadSurface& surface, double p_gauge, const double* x, double* f);

// Enclosed volume (1/6) sum x0.(x1 x x2) [m^3] of the listed triangles at x: summed in blocks of
// kBlock triangles on threads, the partials added in block order (the same for any thread count).
double enclosed_volume(const std::vector<std::array<int, 3>>& triangles, const double* x);
// Volume of triangles + lid fans [m^3].
double enclosed_volume(const std::vector<std::array<int, 3>>& triangles, const std::vector<std::vector<int>>& lids,
                       const double* x);
double enclosed_volume(const LoadSurface& surface, const double* x);

}  // namespace mechanics
