// deal.II's GridIn<2,3> on the project's .msh files: the triangulation the FE reference builds
// has the very vertices, cells, areas, material ids (element groups) and boundary ids (boundary
// curves) of the geometry::Mesh the spring-mass solver uses.
#include "fem_reference/mesh_reader.hpp"
#include "geometry/components.hpp"
#include "geometry/msh_io.hpp"
#include "geometry/shapes.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

using fem_reference::MshReader;
using fem_reference::TriangulationInfo;
using geometry::Mesh;

namespace {

// A fresh directory under the system temporary directory, removed at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("inflate_fem_reference_" + tag + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Material ids write_msh(mesh, path, groups) assigns: group k -> k+1 (empty groups have no
// cells), triangles in none of the groups -> 0.
std::map<unsigned, unsigned> expected_material_ids(const Mesh& mesh,
                                                   const std::vector<std::string>& groups) {
  std::map<unsigned, unsigned> count;
  std::vector<bool> grouped(mesh.num_triangles(), false);
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const auto& g = mesh.element_groups.at(groups[k]);
    if (!g.empty()) count[static_cast<unsigned>(k + 1)] = static_cast<unsigned>(g.size());
    for (int t : g) grouped[t] = true;
  }
  unsigned ungrouped = 0;
  for (bool b : grouped) ungrouped += b ? 0 : 1;
  if (ungrouped) count[0] = ungrouped;
  return count;
}

// Boundary ids: boundary curve c (name order) -> c+1; write_msh writes no other lines.
std::map<unsigned, unsigned> expected_boundary_ids(const Mesh& mesh) {
  std::map<unsigned, unsigned> count;
  unsigned c = 0;
  for (const auto& [name, edges] : mesh.boundary_curves) {
    ++c;
    if (!edges.empty()) count[c] = static_cast<unsigned>(edges.size());
  }
  return count;
}

std::vector<std::string> all_group_names(const Mesh& mesh) {
  std::vector<std::string> names;
  for (const auto& [name, g] : mesh.element_groups) names.push_back(name);
  return names;
}

// deal.II vertex v sits at mesh node node_of_vertex[v]: found by position (the ASCII .msh
// round trip keeps coordinates to ~1e-16 relative); -1 if no node is that close.
std::vector<int> node_of_vertex(const Mesh& mesh, const TriangulationInfo& info) {
  double scale = 0;
  for (const auto& x : mesh.positions) scale = std::max(scale, x.cwiseAbs().maxCoeff());
  const double tol = 1e-12 * scale;
  std::vector<int> node(info.vertices.size(), -1);
  for (std::size_t v = 0; v < info.vertices.size(); ++v) {
    const geometry::Vec3 p(info.vertices[v][0], info.vertices[v][1], info.vertices[v][2]);
    for (int i = 0; i < mesh.num_nodes(); ++i)
      if ((mesh.positions[i] - p).cwiseAbs().maxCoeff() <= tol) {
        node[v] = i;
        break;
      }
  }
  return node;
}

void check_same_mesh(const Mesh& mesh, const TriangulationInfo& info,
                     const std::vector<std::string>& groups) {
  BOOST_CHECK_EQUAL(info.n_vertices, static_cast<unsigned>(mesh.num_nodes()));
  BOOST_CHECK_EQUAL(info.n_active_cells, static_cast<unsigned>(mesh.num_triangles()));
  const double area = geometry::total_area(mesh);
  BOOST_CHECK_SMALL(std::abs(info.total_measure - area) / area, 1e-12);
  const auto materials = expected_material_ids(mesh, groups);
  BOOST_CHECK(info.cells_per_material_id == materials);
  const auto boundaries = expected_boundary_ids(mesh);
  BOOST_CHECK(info.boundary_faces_per_id == boundaries);

  // Same mesh: the vertices are the mesh nodes (a bijection, the identity) and cell c
  // is triangle c with its node order (hence its orientation).
  BOOST_REQUIRE_EQUAL(info.vertices.size(), static_cast<std::size_t>(mesh.num_nodes()));
  BOOST_REQUIRE_EQUAL(info.cell_vertices.size(), static_cast<std::size_t>(mesh.num_triangles()));
  const std::vector<int> node = node_of_vertex(mesh, info);
  std::vector<int> hits(mesh.num_nodes(), 0);
  int unmatched = 0, identity = 0;
  for (std::size_t v = 0; v < node.size(); ++v) {
    if (node[v] < 0) ++unmatched; else ++hits[node[v]];
    identity += node[v] == static_cast<int>(v) ? 1 : 0;
  }
  BOOST_CHECK_EQUAL(unmatched, 0);
  BOOST_CHECK(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; }));
  int other_cells = 0;
  for (int c = 0; c < mesh.num_triangles(); ++c)
    for (int k = 0; k < 3; ++k)
      if (node[info.cell_vertices[c][k]] != mesh.triangles[c][k]) {
        ++other_cells;
        break;
      }
  BOOST_CHECK_EQUAL(other_cells, 0);
  // write_msh puts all nodes in one block in tag order: deal.II vertex v is mesh node v.
  BOOST_CHECK_EQUAL(identity, mesh.num_nodes());
  BOOST_TEST_MESSAGE(mesh.num_nodes() << " vertices (" << identity << " keep their geometry index), "
                     << mesh.num_triangles() << " cells, " << info.cells_per_material_id.size()
                     << " material ids, " << info.boundary_faces_per_id.size()
                     << " boundary ids, area " << info.total_measure);
}

// write_msh with the given (disjoint) groups, read back with both deal.II readers.
void check_round_trip(const Mesh& mesh, const std::vector<std::string>& groups,
                      const std::string& tag) {
  TempDir dir(tag);
  const std::string path = dir.file(tag + ".msh");
  geometry::write_msh(mesh, path, groups);
  for (const MshReader reader : {MshReader::gmsh_api, MshReader::stream}) {
    BOOST_TEST_CONTEXT(tag << (reader == MshReader::gmsh_api ? " (gmsh API reader)"
                                                             : " (stream reader)")) {
      check_same_mesh(mesh, fem_reference::read_gmsh_triangulation(path, reader), groups);
    }
  }
}

}  // namespace

BOOST_AUTO_TEST_SUITE(fem_reference_grid_in)

BOOST_AUTO_TEST_CASE(disc_with_rim_boundary) {
  const Mesh disc = geometry::make_disc(1.0, 0.2);
  BOOST_REQUIRE_EQUAL(disc.boundary_curves.count("rim"), 1u);
  check_round_trip(disc, all_group_names(disc), "disc");
}

BOOST_AUTO_TEST_CASE(capped_cylinder_structured_wall) {
  const Mesh cyl = geometry::make_capped_cylinder(0.012, 0.2, 0.004, true);
  check_round_trip(cyl, {"wall", "cap_bottom", "cap_top"}, "cylinder");
}

BOOST_AUTO_TEST_CASE(sphere) {
  const Mesh sphere = geometry::make_sphere(1.0, 0.25);
  check_round_trip(sphere, all_group_names(sphere), "sphere");
}

BOOST_AUTO_TEST_CASE(torus_structured) {
  const Mesh torus = geometry::make_torus_structured(1.8, 0.3, geometry::paper_torus_n_major,
                                                     geometry::paper_torus_n_minor);
  check_round_trip(torus, all_group_names(torus), "torus");
}

// The tube's bulkhead rims are non-manifold (two wall cells and one bulkhead cell per rim
// edge). deal.II 9.4 builds that Triangulation<2,3> without complaint (Release and Debug
// library) but a cell can have only two neighbours per edge, so neighbour links across the rims
// are broken: read_gmsh_triangulation refuses such meshes. The FE model has to decide how to
// carry bulkheads (e.g. one triangulation per surface patch with duplicated rim nodes tied by
// constraints). A single-compartment tube (no bulkhead) is manifold and reads normally.
BOOST_AUTO_TEST_CASE(tube_with_bulkheads_is_rejected_as_non_manifold) {
  const Mesh tube = geometry::make_tube(0.06, 0.6, 0.03, 3);
  std::vector<std::string> groups;  // disjoint: wall_<k>, caps, bulkheads (not "wall")
  for (const auto& [name, g] : tube.element_groups)
    if (name != "wall") groups.push_back(name);
  TempDir dir("tube");
  const std::string path = dir.file("tube3.msh");
  geometry::write_msh(tube, path, groups);
  for (const MshReader reader : {MshReader::gmsh_api, MshReader::stream}) {
    BOOST_CHECK_EXCEPTION(fem_reference::read_gmsh_triangulation(path, reader),
                          std::runtime_error, [&](const std::runtime_error& e) {
                            const std::string what = e.what();
                            BOOST_TEST_MESSAGE(what);
                            return what.find(path) != std::string::npos &&
                                   what.find("non-manifold") != std::string::npos;
                          });
  }
}

BOOST_AUTO_TEST_CASE(tube_single_compartment) {
  const Mesh tube = geometry::make_tube(0.06, 0.6, 0.03, 1);
  std::vector<std::string> groups;
  for (const auto& [name, g] : tube.element_groups)
    if (name != "wall") groups.push_back(name);
  check_round_trip(tube, groups, "tube1");
}

// Overlapping groups ("all" = wall + caps): the gmsh-API reader gives each entity one of its
// physical tags; the stream reader rejects the file.
BOOST_AUTO_TEST_CASE(overlapping_groups) {
  const Mesh cyl = geometry::make_capped_cylinder(0.012, 0.2, 0.004, true);
  TempDir dir("overlap");
  const std::string path = dir.file("cylinder_all.msh");
  geometry::write_msh(cyl, path);  // tags: all 1, cap_bottom 2, cap_top 3, wall 4
  const TriangulationInfo info = fem_reference::read_gmsh_triangulation(path);
  BOOST_CHECK_EQUAL(info.n_active_cells, static_cast<unsigned>(cyl.num_triangles()));
  // the last tag of each entity wins, i.e. the specific group, not "all"
  const std::map<unsigned, unsigned> expected{
      {2u, static_cast<unsigned>(cyl.element_groups.at("cap_bottom").size())},
      {3u, static_cast<unsigned>(cyl.element_groups.at("cap_top").size())},
      {4u, static_cast<unsigned>(cyl.element_groups.at("wall").size())}};
  BOOST_CHECK(info.cells_per_material_id == expected);
  BOOST_CHECK_EXCEPTION(fem_reference::read_gmsh_triangulation(path, MshReader::stream),
                        std::runtime_error, [&](const std::runtime_error& e) {
                          const std::string what = e.what();
                          return what.find(path) != std::string::npos &&
                                 what.find("More than one tag") != std::string::npos;
                        });
}

BOOST_AUTO_TEST_CASE(unreadable_files_name_the_path) {
  TempDir dir("bad");
  const std::string missing = dir.file("missing.msh");
  const std::string garbage = dir.file("garbage.msh");
  {
    std::ofstream out(garbage);
    out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\nthis is not a mesh\n";
  }
  auto names_path = [](const std::string& path) {
    return [path](const std::runtime_error& e) {
      BOOST_TEST_MESSAGE(e.what());
      return std::string(e.what()).find(path) != std::string::npos;
    };
  };
  for (const MshReader reader : {MshReader::gmsh_api, MshReader::stream}) {
    BOOST_CHECK_EXCEPTION(fem_reference::read_gmsh_triangulation(missing, reader),
                          std::runtime_error, names_path(missing));
    BOOST_CHECK_EXCEPTION(fem_reference::read_gmsh_triangulation(garbage, reader),
                          std::runtime_error, names_path(garbage));
  }
  // gmsh is left usable for geometry after a failed deal.II/gmsh read
  BOOST_CHECK_NO_THROW(geometry::make_disc(1.0, 0.5));
}

BOOST_AUTO_TEST_SUITE_END()
