#pragma once
// .msh v4.1 through the gmsh API. Physical groups: one per element group (dim 2) and one per
// boundary curve (dim 1); node numbering is kept (node i is gmsh tag i+1).

#include "geometry/mesh.hpp"

#include <string>
#include <vector>

namespace geometry {

// ASCII .msh 4.1. Triangle t is element t+1 and keeps its node order; boundary curve edges are
// 2-node line elements (their directions kept), numbered after the triangles. Each distinct
// combination of element groups holding a triangle is one discrete surface, so every triangle
// lies on exactly one entity and the physical surface of a group is the union of the surfaces
// whose combination contains it (e.g. "all" = "wall" + "cap_bottom" + "cap_top"). Physical tags
// (= deal.II material / boundary ids): surfaces 1.. in element-group (name) order, curves 1.. in
// boundary-curve (name) order; empty element groups are skipped. Nodes are classified on the
// first surface using them.
// No physical points and no seam lines are written; node groups that are not boundary curves
// (e.g. the disc's "centre") are therefore NOT stored in the file.
// Note: deal.II's stream reader (GridIn::read_msh(std::istream&)) rejects entities carrying more
// than one physical tag; its gmsh-API reader (GridIn::read_msh(filename)) accepts them. For the
// stream reader, write disjoint groups only with the overload below.
// Throws std::invalid_argument for inconsistent meshes, std::runtime_error naming the path if
// gmsh cannot write it.
void write_msh(const Mesh& mesh, const std::string& path);
// Same, with physical surfaces only for the listed element groups, tagged 1.. in the order given
// (all triangles are still written), e.g. {"wall", "cap_bottom", "cap_top"} for a cylinder.
void write_msh(const Mesh& mesh, const std::string& path,
               const std::vector<std::string>& element_groups);
// Reads a file written by write_msh (or any triangle .msh): node order by tag, triangles ordered
// by element tag, physical surface groups become element groups, physical curve groups become
// boundary curves (line elements ordered by tag) and node groups of the same name. Unnamed
// physical groups are called "physical_<dim>_<tag>". Throws std::runtime_error naming the path.
// Before gmsh sees the file, its declared sizes are checked against its length (check_msh_sizes):
// gmsh reserves memory for the counts a header declares, so a few bytes could make it allocate
// gigabytes or throw std::bad_alloc.
Mesh read_msh(const std::string& path);

// An ASCII .msh (2.2 or 4.x) read token by token in gmsh's order, its sections $PhysicalNames,
// $Entities, $Nodes and $Elements walked: every count (entities, blocks, nodes, elements, tags
// of an entity, names) must fit in the file's `bytes` (a count needs at least one byte per item).
// Throws std::runtime_error("declares N nodes in a file of B bytes") otherwise. A binary file,
// or a section this scan does not know how to walk, is left to gmsh from there on.
void check_msh_sizes(const std::string& text);

}  // namespace geometry
