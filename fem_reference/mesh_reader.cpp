// The deal.II side of mesh_reader.hpp. deal.II headers make this translation unit slow to
// compile (~10-15 s): keep the deal.II code of fem_reference in few files.
#include "fem_reference/mesh_reader.hpp"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/reference_cell.h>
#include <deal.II/grid/tria.h>

#include <gmsh.h>

#include <exception>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fem_reference {

namespace {

constexpr int dim = 2;
constexpr int spacedim = 3;

void read_into(dealii::Triangulation<dim, spacedim>& tria, const std::string& path,
               MshReader reader) {
  dealii::GridIn<dim, spacedim> grid_in;
  grid_in.attach_triangulation(tria);
#ifdef DEAL_II_GMSH_WITH_API
  if (reader == MshReader::gmsh_api) {
    try {
      grid_in.read_msh(path);
    } catch (...) {
      // GridIn::read_msh(filename) calls gmsh::initialize() ... gmsh::finalize() but does not
      // finalize when it throws half-way; leave gmsh clean for the next user.
      try {
        gmsh::finalize();
      } catch (...) {
      }
      throw;
    }
    return;
  }
#endif
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open the file");
  grid_in.read_msh(in);
}

// Edges (deal.II lines) used by more than two cells. Triangulation<2,3> stores two neighbours
// per line; deal.II 9.4 (Release and Debug library alike) builds such meshes without complaint
// and leaves the extra cells with non-reciprocal neighbour links.
unsigned count_non_manifold_edges(const dealii::Triangulation<dim, spacedim>& tria) {
  std::vector<unsigned> users(tria.n_raw_lines(), 0);
  for (const auto& cell : tria.active_cell_iterators())
    for (const unsigned f : cell->face_indices()) ++users[cell->face(f)->index()];
  unsigned n = 0;
  for (unsigned u : users) n += u > 2 ? 1 : 0;
  return n;
}

TriangulationInfo summarise(const dealii::Triangulation<dim, spacedim>& tria) {
  TriangulationInfo info{};
  info.n_vertices = tria.n_used_vertices();
  info.n_active_cells = tria.n_active_cells();
  info.vertices.reserve(tria.n_vertices());
  for (const auto& p : tria.get_vertices()) info.vertices.push_back({p[0], p[1], p[2]});
  info.cell_vertices.reserve(tria.n_active_cells());
  for (const auto& cell : tria.active_cell_iterators()) {
    info.cell_vertices.push_back(
        {cell->vertex_index(0), cell->vertex_index(1), cell->vertex_index(2)});
    ++info.cells_per_material_id[cell->material_id()];
    for (const unsigned f : cell->face_indices())
      if (cell->face(f)->at_boundary()) ++info.boundary_faces_per_id[cell->face(f)->boundary_id()];
  }
  // Sum of JxW with the linear simplex mapping and a simplex quadrature (exact for flat
  // triangles). Not GridTools::volume: in deal.II 9.4 it integrates with QGauss<dim> whatever
  // the cell type, which on triangles returns twice the area (the unit square's weights).
  const dealii::MappingFE<dim, spacedim> mapping(dealii::FE_SimplexP<dim, spacedim>(1));
  const dealii::FE_Nothing<dim, spacedim> fe(dealii::ReferenceCells::Triangle);
  const dealii::QGaussSimplex<dim> quadrature(1);
  dealii::FEValues<dim, spacedim> fe_values(mapping, fe, quadrature, dealii::update_JxW_values);
  info.total_measure = 0;
  for (const auto& cell : tria.active_cell_iterators()) {
    fe_values.reinit(cell);
    for (const unsigned q : fe_values.quadrature_point_indices())
      info.total_measure += fe_values.JxW(q);
  }
  return info;
}

}  // namespace

TriangulationInfo read_gmsh_triangulation(const std::string& msh_path, MshReader reader) {
  const std::string where = "read_gmsh_triangulation(" + msh_path + "): ";
  {
    std::ifstream probe(msh_path);
    if (!probe) throw std::runtime_error(where + "cannot open the file");
  }
  dealii::Triangulation<dim, spacedim> tria;
  try {
    read_into(tria, msh_path, reader);
  } catch (const dealii::ExceptionBase& e) {
    // what() is deal.II's multi-line report (condition, message, stack trace)
    throw std::runtime_error(where + "deal.II could not read it: " + e.what());
  } catch (const std::string& text) {  // gmsh 4.8 reports errors as std::string
    throw std::runtime_error(where + "gmsh could not read it: " + text);
  } catch (const char* text) {
    throw std::runtime_error(where + "gmsh could not read it: " + std::string(text ? text : ""));
  } catch (const std::exception& e) {
    throw std::runtime_error(where + e.what());
  }
  if (tria.n_active_cells() == 0) throw std::runtime_error(where + "the file holds no cells");
  for (const auto& cell : tria.active_cell_iterators())
    if (cell->reference_cell() != dealii::ReferenceCells::Triangle)
      throw std::runtime_error(where + "cell " + std::to_string(cell->active_cell_index()) +
                               " is not a triangle (only 3-node triangles are supported)");
  if (const unsigned n = count_non_manifold_edges(tria))
    throw std::runtime_error(
        where + "non-manifold mesh: " + std::to_string(n) +
        " edges are shared by more than two cells (e.g. the bulkhead rims of a multi-compartment "
        "body); deal.II's Triangulation<2,3> holds at most two cells per edge and would build "
        "inconsistent neighbour information");
  return summarise(tria);
}

}  // namespace fem_reference
