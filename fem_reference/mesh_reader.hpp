#pragma once
// Reading the project's .msh v4.1 files into a deal.II Triangulation<2,3> (the FE reference's
// mesh) and a summary of what deal.II made of them. Public header without deal.II: other folders
// and the tests include it; the deal.II code is confined to mesh_reader.cpp.
//
// What deal.II 9.4's GridIn<2,3> does with files written by geometry::write_msh (both readers,
// checked in tests/fem_reference/test_grid_in.cpp):
// - one vertex per .msh node and one 3-node simplex cell per triangle, in the .msh element
//   order and with the triangle's node order. Vertex ORDER = the order in which the nodes appear
//   in the file (node blocks per entity), not the node tag: write_msh groups nodes by surface,
//   so on multi-surface meshes deal.II vertex v is in general NOT geometry node v (map through
//   TriangulationInfo::vertices / cell_vertices, or build the Triangulation from the
//   geometry::Mesh directly with create_triangulation when numbering must be identical).
// - material id of a cell = the physical tag of its surface entity; write_msh numbers physical
//   surfaces 1.. in the order of the element groups written (a triangle in no written group
//   gets id 0). Group names are not parsed ("wall" is not an id; only names such as
//   "MaterialID: 7" would be).
//   An entity in several physical groups (e.g. the cylinder's "all" on top of "wall"): the
//   gmsh-API reader keeps the tag it sees last, the stream reader throws ("More than one tag is
//   not supported!"). Write disjoint groups for the FE model, e.g.
//   geometry::write_msh(mesh, path, {"wall", "cap_bottom", "cap_top"}).
// - boundary id of a boundary face = the physical tag of the curve it lies on (write_msh: 1.. in
//   boundary-curve name order); a boundary face on no physical curve gets id 0.
// - non-manifold edges (a multi-compartment tube's bulkhead rims: 3 cells per edge) are
//   accepted silently by deal.II 9.4 (Release and Debug library) with broken neighbour links;
//   read_gmsh_triangulation rejects them, see below.

#include <array>
#include <map>
#include <string>
#include <vector>

namespace fem_reference {

// A Triangulation<2,3> as deal.II built it.
struct TriangulationInfo {
  unsigned n_vertices;                                 // #vertices (used)
  unsigned n_active_cells;                             // #cells (triangles)
  std::map<unsigned, unsigned> cells_per_material_id;  // material id -> #cells
  std::map<unsigned, unsigned> boundary_faces_per_id;  // boundary id -> #boundary faces (edges)
  double total_measure;                                // sum of cell areas [m^2]
  std::vector<std::array<double, 3>> vertices;         // #vertices positions [m], deal.II order
  std::vector<std::array<unsigned, 3>> cell_vertices;  // #cells vertex indices, deal.II order
};

// Which GridIn::read_msh overload to use.
enum class MshReader {
  gmsh_api,  // GridIn::read_msh(filename): through the gmsh library (deal.II built with gmsh)
  stream     // GridIn::read_msh(std::istream&): deal.II's own .msh parser
};

// Reads the .msh file (v4.1, 3-node triangles in 3D, e.g. from geometry::write_msh) with
// dealii::GridIn<2,3> into a Triangulation<2,3> and summarises it. total_measure = sum of JxW
// with MappingFE(FE_SimplexP<2,3>(1)) and QGaussSimplex<2>(1) (exact for flat triangles).
// If deal.II was built without the gmsh API, MshReader::gmsh_api falls back to the stream reader.
// The gmsh-API reader initialises and finalises gmsh itself: do not call it while another thread
// uses gmsh (geometry's gmsh session lock does not cover deal.II's gmsh calls).
// Throws std::runtime_error naming the path if the file cannot be opened, deal.II or gmsh cannot
// read it, it holds no cells or a cell other than a triangle, or the mesh is non-manifold (an
// edge shared by more than two cells: Triangulation<2,3> cannot represent it).
TriangulationInfo read_gmsh_triangulation(const std::string& msh_path,
                                          MshReader reader = MshReader::gmsh_api);

}  // namespace fem_reference
