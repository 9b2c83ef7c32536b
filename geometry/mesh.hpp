#pragma once
// Triangle surface mesh shared by every solver: the same data crosses to springmass and to the
// FE reference (and is written to the same .msh file), so both always run on identical meshes.

#include <Eigen/Core>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace geometry {

using Vec3 = Eigen::Vector3d;

struct Mesh {
  std::vector<Vec3> positions;               // #nodes reference positions [m]
  std::vector<std::array<int, 3>> triangles;  // #triangles node indices; (x1-x0)x(x2-x0) points
                                              // outward on closed surfaces, +z on flat discs
  // Named node sets (sorted, unique node indices), e.g. "rim", "centre".
  std::map<std::string, std::vector<int>> node_groups;
  // Named triangle sets (sorted triangle indices), e.g. "membrane", "wall", "cap_top".
  std::map<std::string, std::vector<int>> element_groups;
  // Named boundary curves as edge lists (written as physical curves in .msh); the node group of
  // the same name holds exactly their nodes.
  std::map<std::string, std::vector<std::array<int, 2>>> boundary_curves;

  int num_nodes() const { return static_cast<int>(positions.size()); }
  int num_triangles() const { return static_cast<int>(triangles.size()); }
};

// Area of triangle t [m^2].
double triangle_area(const Mesh& mesh, int t);
// Sum of triangle areas [m^2].
double total_area(const Mesh& mesh);
// Enclosed volume (1/6) sum x0.(x1 x x2) [m^3]; meaningful for closed, outward-oriented surfaces.
double enclosed_volume(const Mesh& mesh);
// Shortest edge [m] (+infinity for a mesh without triangles).
double min_edge_length(const Mesh& mesh);
// Unique undirected edges (i < j), sorted.
std::vector<std::array<int, 2>> unique_edges(const Mesh& mesh);
// Node group by name; throws std::invalid_argument naming the group if absent.
const std::vector<int>& node_group(const Mesh& mesh, const std::string& name);

// Mean length of the unique edges [m] (0 for a mesh without triangles).
double mean_edge_length(const Mesh& mesh);
// Boundary edges: edges used by exactly one triangle, directed as in that triangle (so that a
// +z-oriented flat mesh is traversed counter-clockwise), sorted lexicographically.
std::vector<std::array<int, 2>> boundary_edges(const Mesh& mesh);
// Orders directed edges that form closed loops (or open chains) head to tail: each loop starts at
// its smallest node index; loops follow each other by increasing start node. Throws
// std::invalid_argument if a node has more than one outgoing or incoming edge.
std::vector<std::array<int, 2>> chain_edges(std::vector<std::array<int, 2>> edges);
// Sorted unique node indices of an edge list.
std::vector<int> edge_nodes(const std::vector<std::array<int, 2>>& edges);
// Makes triangle orientation consistent (breadth-first over edge-adjacent triangles, flipping a
// neighbour whenever it runs through a shared edge in the same direction), then flips each
// connected component whose enclosed volume is negative, so closed surfaces end up with
// outward normals. Flipping swaps triangle nodes 1 and 2 (element groups stay valid).
// Throws std::runtime_error for non-manifold edges (> 2 triangles) or non-orientable surfaces.
void orient_outward(Mesh& mesh);

}  // namespace geometry
