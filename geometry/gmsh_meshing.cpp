#include "geometry/gmsh_meshing.hpp"

#include <gmsh.h>

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace geometry::detail {

std::string num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

void require_positive(double value, const char* name, const char* function) {
  if (!(std::isfinite(value) && value > 0.0))
    throw std::invalid_argument(std::string(function) + ": " + name + " must be positive and finite (got " +
                                num(value) + ")");
}

void require_edge_not_larger(double edge_length, double size, const char* size_name,
                             const char* function) {
  if (edge_length > size)
    throw std::invalid_argument(std::string(function) + ": edge_length (" + num(edge_length) +
                                ") must not exceed the " + size_name + " (" + num(size) + ")");
}

// Uniform target size h, Frontal-Delaunay, curvature-blind (the target is set by the caller).
void set_uniform_meshing_options(double h) {
  gmsh::option::setNumber("Mesh.MeshSizeMin", h);
  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 1);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
  gmsh::option::setNumber("Mesh.Algorithm", 6);  // Frontal-Delaunay
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  gmsh::option::setNumber("Mesh.RecombineAll", 0);
  gmsh::option::setNumber("Mesh.Optimize", 1);
}


// Collects every node (all dimensions, including boundary nodes; deduplicated by tag) and every
// 3-node triangle of the current model; nodes not used by a triangle are dropped; the rest are
// renumbered 0..n-1 by increasing gmsh tag. Throws if a surface holds another element type.
GmshTriangles collect_triangles() {
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, true, false);
  std::map<std::size_t, Vec3> node_of_tag;
  for (std::size_t i = 0; i < node_tags.size(); ++i)
    node_of_tag.emplace(node_tags[i], Vec3(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]));

  GmshTriangles out;
  std::vector<std::array<std::size_t, 3>> tag_triangles;
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  for (const auto& [dim, tag] : surfaces) {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> element_tags, element_nodes;
    gmsh::model::mesh::getElements(types, element_tags, element_nodes, dim, tag);
    for (std::size_t k = 0; k < types.size(); ++k) {
      if (types[k] != 2)
        throw std::runtime_error("gmsh produced elements of type " + std::to_string(types[k]) +
                                 " on surface " + std::to_string(tag) +
                                 " (only 3-node triangles, type 2, are supported)");
      const auto& nodes = element_nodes[k];
      for (std::size_t e = 0; e + 2 < nodes.size(); e += 3) {
        tag_triangles.push_back({nodes[e], nodes[e + 1], nodes[e + 2]});
        out.surface_of_triangle.push_back(tag);
      }
    }
  }
  std::map<std::size_t, int> used;
  for (const auto& tri : tag_triangles)
    for (std::size_t tag : tri) used.emplace(tag, 0);
  int next = 0;
  for (auto& [tag, index] : used) {
    auto it = node_of_tag.find(tag);
    if (it == node_of_tag.end())
      throw std::runtime_error("gmsh triangle refers to unknown node tag " + std::to_string(tag));
    index = next++;
    out.mesh.positions.push_back(it->second);
    out.index_of_tag.emplace(tag, index);
  }
  out.mesh.triangles.reserve(tag_triangles.size());
  for (const auto& tri : tag_triangles)
    out.mesh.triangles.push_back({used[tri[0]], used[tri[1]], used[tri[2]]});
  if (out.mesh.triangles.empty()) throw std::runtime_error("gmsh produced no triangles");
  return out;
}

void require_count(int value, int minimum, const char* name, const char* function) {
  if (value < minimum)
    throw std::invalid_argument(std::string(function) + ": " + name + " must be >= " +
                                std::to_string(minimum) + " (got " + std::to_string(value) + ")");
}

std::vector<int> all_indices(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}


}  // namespace geometry::detail
