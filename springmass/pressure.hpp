#pragma once
// Follower pressure load and enclosed volume (physics.md §1 "Pressure load"): node force
// sum over faces (p - p_a) A_f n_f / 3 = (p - p_a) dV/dx_i on a closed surface, so the load is
// work-consistent with V = (1/6) sum x0.(x1 x x2).

#include <array>
#include <vector>

namespace springmass {

// f += p_gauge * (1/6) (x1-x0)x(x2-x0) on each node of each listed triangle.
// x, f: #nodes*3 [m], [N]; p_gauge [Pa]; triangles: node index triples.
void add_pressure_forces(const std::vector<std::array<int, 3>>& triangles, double p_gauge,
                         const double* x, double* f);

// Enclosed volume (1/6) sum x0.(x1 x x2) [m^3] of the listed triangles at x.
double enclosed_volume(const std::vector<std::array<int, 3>>& triangles, const double* x);

// Lids (geometry::Lid, oriented rings): each ring's fan over its centroid c closes the surface.
// f += p_gauge (1/6) (x_k - c) x (x_{k+1} - c) on ring nodes k, k+1 and on c, c's share split
// equally among the ring nodes: the exact p dV/dx of the closed volume (c = mean of the ring).
void add_lid_pressure_forces(const std::vector<std::vector<int>>& lids, double p_gauge, const double* x, double* f);
// Volume of triangles + lid fans [m^3].
double enclosed_volume(const std::vector<std::array<int, 3>>& triangles, const std::vector<std::vector<int>>& lids,
                       const double* x);

}  // namespace springmass
