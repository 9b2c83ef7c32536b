#pragma once
// Locality renumbering of a mesh (issue #17, item 1): triangles along a 3D Hilbert curve through
// the reference positions, nodes numbered as the triangles first touch them, so that the nodes of a
// triangle and the triangles of a neighbourhood sit close together in memory (a gmsh mesh
// scatters them: median index spread 155 k at 10^6 triangles). The solvers run on the renumbered
// mesh; every output goes back to the user's numbering through the Numbering below.

#include "geometry/mesh.hpp"

#include <vector>

namespace geometry {

// A renumbering: solver index -> user index, and the inverses.
//   user_node[i]     = the user's (generated or read) index of solver node i
//   user_triangle[t] = the user's index of solver triangle t
// Empty vectors = the identity (no renumbering).
struct Numbering {
  std::vector<int> user_node, user_triangle;
  std::vector<int> solver_node, solver_triangle;  // the inverses: user index -> solver index
  bool identity() const { return user_node.empty(); }
  int to_user_node(int i) const { return identity() ? i : user_node[i]; }
  int to_solver_node(int i) const { return identity() ? i : solver_node[i]; }
  int to_user_triangle(int t) const { return identity() ? t : user_triangle[t]; }
  int to_solver_triangle(int t) const { return identity() ? t : solver_triangle[t]; }
};

// The triangles in the order of a 3D Hilbert curve through the nodes (21 bits per axis over the
// bounding box of the reference positions; each triangle keyed by its nodes' curve positions,
// smallest first; ties by index), then the nodes numbered by first touch in that triangle order
// (a node's index = the order in which the sweep first meets it). Deterministic.
Numbering hilbert_numbering(const Mesh& mesh);

// Nodes appended after a renumbered mesh's (the cables' interior, point and anchor nodes): they
// keep their index in both numberings, so that the numbering covers all `total_nodes` nodes.
void append_nodes(Numbering& numbering, int total_nodes);

// The mesh in the solver's numbering: positions permuted, triangle node indices relabelled
// (each triangle keeps its node order, so its orientation and frame), triangles permuted; node
// and element groups, boundary curves, compartments (triangles re-sorted with their signs) and
// lid rings (order kept) relabelled.
Mesh renumbered(const Mesh& mesh, const Numbering& numbering);
// #nodes positions (user order) -> solver order.
std::vector<Vec3> to_solver_order(const std::vector<Vec3>& user_positions, const Numbering& numbering);

// Solver-order arrays back to the user's order (identity numberings copy; an array that does not
// cover every node or triangle of a numbering throws std::invalid_argument):
// per-node data with `width` values per node, per-triangle data with `width` values per triangle.
std::vector<double> node_data_to_user(const std::vector<double>& solver, int width, const Numbering& numbering);
std::vector<double> triangle_data_to_user(const std::vector<double>& solver, int width, const Numbering& numbering);
// Solver-order node positions -> user order.
std::vector<Vec3> positions_to_user(const std::vector<Vec3>& solver, const Numbering& numbering);
// Solver-order triangles -> the user's triangles (user order, user node indices).
std::vector<std::array<int, 3>> triangles_to_user(const std::vector<std::array<int, 3>>& solver,
                                                  const Numbering& numbering);

// Median over triangles of (largest - smallest node index): the locality measure of a numbering.
double median_index_spread(const Mesh& mesh);

}  // namespace geometry
