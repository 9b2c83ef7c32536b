#pragma once
// Internal to geometry/ (do not include outside geometry/*.cpp): what every gmsh-based mesh
// builder shares — argument checks, uniform meshing options, and collecting gmsh's triangles into
// a compact Mesh.

#include "geometry/mesh.hpp"

#include <cstddef>
#include <string>
#include <unordered_map>
#include <vector>

namespace geometry::detail {

std::string num(double x);  // 6 significant digits, for messages
// std::invalid_argument("<function>: <name> must be positive and finite (got x)") otherwise.
void require_positive(double value, const char* name, const char* function);
void require_edge_not_larger(double edge_length, double size, const char* size_name, const char* function);
void require_count(int value, int minimum, const char* name, const char* function);

// Uniform target size h, Frontal-Delaunay, curvature-blind (the target is set by the caller).
void set_uniform_meshing_options(double h);

// What came out of gmsh: a compact mesh plus, per triangle, the gmsh surface it lies on, and the
// gmsh node tag -> mesh index map.
struct GmshTriangles {
  Mesh mesh;
  std::vector<int> surface_of_triangle;
  std::unordered_map<std::size_t, int> index_of_tag;
};

// Every 3-node triangle of the current model and the nodes they use (deduplicated by tag, unused
// nodes dropped), renumbered 0..n-1 by increasing gmsh tag. Throws for other element types.
GmshTriangles collect_triangles();

std::vector<int> all_indices(int n);  // 0 .. n-1

}  // namespace geometry::detail
