// .msh 4.1 through gmsh: exact round trips and the file structure deal.II's GridIn<2,3> needs
// (triangles and boundary line elements only, no physical points, no seam lines).
#include "geometry/msh_io.hpp"
#include "geometry/shapes.hpp"
#include "geometry_test_utils.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

using geometry::Mesh;
using geometry::Vec3;

namespace {

// The parts of an ASCII .msh 4.1 file we check, parsed independently of gmsh.
struct MshSummary {
  std::string version_line;
  std::map<int, std::vector<std::string>> physical_names;  // dim -> names
  int n_points = -1, n_curves = -1, n_surfaces = -1, n_volumes = -1;
  std::vector<int> physicals_per_surface;
  std::map<int, std::size_t> elements_of_type;  // element type -> count
  std::map<int, std::set<int>> types_of_dim;
  std::size_t n_nodes = 0;
};

MshSummary summarise(const std::string& path) {
  std::istringstream in(geometry_test::read_text(path));
  MshSummary s;
  std::string line;
  while (std::getline(in, line)) {
    if (line == "$MeshFormat") {
      std::getline(in, s.version_line);
    } else if (line == "$PhysicalNames") {
      int n;
      in >> n;
      for (int i = 0; i < n; ++i) {
        int dim, tag;
        std::string name;
        in >> dim >> tag;
        std::getline(in, name);
        s.physical_names[dim].push_back(name.substr(name.find('"')));
      }
    } else if (line == "$Entities") {
      in >> s.n_points >> s.n_curves >> s.n_surfaces >> s.n_volumes;
      std::getline(in, line);
      for (int i = 0; i < s.n_points + s.n_curves + s.n_surfaces; ++i) {
        std::getline(in, line);
        if (i >= s.n_points + s.n_curves) {
          std::istringstream l(line);
          double tag, b[6];
          int n_phys;
          l >> tag >> b[0] >> b[1] >> b[2] >> b[3] >> b[4] >> b[5] >> n_phys;
          s.physicals_per_surface.push_back(n_phys);
        }
      }
    } else if (line == "$Nodes") {
      std::size_t blocks, min_tag, max_tag;
      in >> blocks >> s.n_nodes >> min_tag >> max_tag;
    } else if (line == "$Elements") {
      std::size_t blocks, n, min_tag, max_tag;
      in >> blocks >> n >> min_tag >> max_tag;
      for (std::size_t b = 0; b < blocks; ++b) {
        int dim, entity, type;
        std::size_t count;
        in >> dim >> entity >> type >> count;
        std::getline(in, line);
        for (std::size_t e = 0; e < count; ++e) std::getline(in, line);
        s.elements_of_type[type] += count;
        s.types_of_dim[dim].insert(type);
      }
    }
  }
  return s;
}

void check_identical(const Mesh& a, const Mesh& b, bool node_groups_from_curves_only) {
  BOOST_REQUIRE(a.num_nodes() == b.num_nodes());
  double worst = 0.0;
  for (int i = 0; i < a.num_nodes(); ++i)
    for (int d = 0; d < 3; ++d) {
      const double x = a.positions[i][d], y = b.positions[i][d];
      if (x == y) continue;
      worst = std::max(worst, std::abs(x - y) / std::abs(x));
    }
  BOOST_TEST_MESSAGE("round trip: worst relative position change " << worst);
  BOOST_TEST(worst <= 1e-15);
  BOOST_TEST((a.triangles == b.triangles));
  BOOST_TEST((a.element_groups == b.element_groups));
  BOOST_TEST((a.boundary_curves == b.boundary_curves));
  for (const auto& [name, g] : a.node_groups) {
    if (node_groups_from_curves_only && !a.boundary_curves.count(name)) {
      BOOST_TEST(!b.node_groups.count(name), name << " is not a boundary curve: not stored");
      continue;
    }
    BOOST_REQUIRE_MESSAGE(b.node_groups.count(name), "node group " << name);
    BOOST_TEST((b.node_groups.at(name) == g), name);
  }
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_msh_io)

BOOST_AUTO_TEST_CASE(disc_round_trip) {
  geometry_test::TempDir dir("msh_disc");
  const Mesh m = geometry::make_disc(0.012, 0.001);
  const std::string path = dir.file("disc.msh");
  geometry::write_msh(m, path);
  BOOST_TEST(geometry_test::read_text(path).rfind("$MeshFormat\n4.1", 0) == 0u);

  MshSummary s = summarise(path);
  BOOST_TEST(s.version_line.rfind("4.1 0 ", 0) == 0u);  // ASCII
  BOOST_TEST(s.n_points == 0);                         // no point entities at all
  BOOST_TEST(s.n_curves == 1);
  BOOST_TEST(s.n_surfaces == 1);
  BOOST_TEST(s.n_nodes == static_cast<std::size_t>(m.num_nodes()));
  BOOST_TEST(s.physical_names[0].empty());
  BOOST_TEST((s.physical_names[1] == std::vector<std::string>{"\"rim\""}));
  BOOST_TEST((s.physical_names[2] == std::vector<std::string>{"\"membrane\""}));
  BOOST_TEST((s.types_of_dim[2] == std::set<int>{2}));  // 3-node triangles
  BOOST_TEST((s.types_of_dim[1] == std::set<int>{1}));  // 2-node lines, boundary only
  BOOST_TEST(s.types_of_dim.count(0) == 0u);
  BOOST_TEST(s.elements_of_type[2] == static_cast<std::size_t>(m.num_triangles()));
  BOOST_TEST(s.elements_of_type[1] == m.boundary_curves.at("rim").size());

  const Mesh r = geometry::read_msh(path);
  check_identical(m, r, true);
  BOOST_TEST(!r.node_groups.count("centre"));
}

BOOST_AUTO_TEST_CASE(cylinder_round_trip_with_overlapping_groups) {
  geometry_test::TempDir dir("msh_cylinder");
  const Mesh m = geometry::make_capped_cylinder(0.012, 0.2, 0.004);
  const std::string path = dir.file("cylinder.msh");
  geometry::write_msh(m, path);
  MshSummary s = summarise(path);
  // one discrete surface per disjoint set (wall, bottom, top), each also in "all"
  BOOST_TEST(s.n_points == 0);
  BOOST_TEST(s.n_curves == 0);
  BOOST_TEST(s.n_surfaces == 3);
  BOOST_TEST((s.physicals_per_surface == std::vector<int>{2, 2, 2}));
  BOOST_TEST(s.elements_of_type[2] == static_cast<std::size_t>(m.num_triangles()));  // each once
  BOOST_TEST(s.elements_of_type.size() == 1u);
  BOOST_TEST(s.physical_names[2].size() == 4u);

  const Mesh r = geometry::read_msh(path);
  check_identical(m, r, false);
  std::string why;
  BOOST_TEST(geometry_test::is_closed_and_consistent(r, &why), why);
  BOOST_TEST(geometry::enclosed_volume(r) == geometry::enclosed_volume(m),
             boost::test_tools::tolerance(1e-14));

  // only disjoint groups: one physical tag per surface (deal.II's stream reader needs this)
  const std::string disjoint = dir.file("cylinder_disjoint.msh");
  geometry::write_msh(m, disjoint, {"wall", "cap_bottom", "cap_top"});
  MshSummary d = summarise(disjoint);
  BOOST_TEST((d.physicals_per_surface == std::vector<int>{1, 1, 1}));
  const Mesh rd = geometry::read_msh(disjoint);
  BOOST_TEST((rd.triangles == m.triangles));
  BOOST_TEST(rd.element_groups.size() == 3u);
  BOOST_TEST((rd.element_groups.at("wall") == m.element_groups.at("wall")));
  BOOST_TEST(!rd.element_groups.count("all"));
}

BOOST_AUTO_TEST_CASE(rectangle_round_trip_with_four_curves) {
  geometry_test::TempDir dir("msh_rect");
  const Mesh m = geometry::make_structured_rectangle(0.3, 0.1, 6, 2);
  const std::string path = dir.file("rect.msh");
  geometry::write_msh(m, path);
  MshSummary s = summarise(path);
  BOOST_TEST(s.n_points == 0);
  BOOST_TEST(s.n_curves == 4);
  BOOST_TEST(s.physical_names[1].size() == 4u);
  BOOST_TEST(s.elements_of_type[1] == 2u * (6 + 2));
  const Mesh r = geometry::read_msh(path);
  check_identical(m, r, true);
  // corners are in two node groups
  BOOST_TEST(r.node_groups.at("left").front() == 0);
  BOOST_TEST(r.node_groups.at("bottom").front() == 0);
}

BOOST_AUTO_TEST_CASE(ungrouped_triangles_are_kept) {
  geometry_test::TempDir dir("msh_partial");
  Mesh m = geometry::make_structured_rectangle(1.0, 1.0, 4, 4);
  m.element_groups.clear();
  m.element_groups["first_half"] = {};
  for (int t = 0; t < m.num_triangles() / 2; ++t) m.element_groups["first_half"].push_back(t);
  const std::string path = dir.file("partial.msh");
  geometry::write_msh(m, path);
  const Mesh r = geometry::read_msh(path);
  BOOST_TEST((r.triangles == m.triangles));
  BOOST_TEST((r.element_groups == m.element_groups));

  // no groups at all
  m.element_groups.clear();
  m.boundary_curves.clear();
  geometry::write_msh(m, path);
  const Mesh r2 = geometry::read_msh(path);
  BOOST_TEST((r2.triangles == m.triangles));
  BOOST_TEST(r2.element_groups.empty());
}

BOOST_AUTO_TEST_CASE(errors) {
  geometry_test::TempDir dir("msh_errors");
  BOOST_CHECK_EXCEPTION(geometry::read_msh(dir.file("missing.msh")), std::runtime_error,
                        [](const std::runtime_error& e) {
                          return std::string(e.what()).find("missing.msh") != std::string::npos;
                        });
  {
    std::ofstream bad(dir.file("garbage.msh"));
    bad << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\nthis is not a mesh\n";
  }
  BOOST_CHECK_THROW(geometry::read_msh(dir.file("garbage.msh")), std::runtime_error);
  // gmsh is usable again after an error (the session was finalised)
  BOOST_TEST(geometry::make_disc(1.0, 0.5).num_triangles() > 0);

  Mesh m = geometry::make_structured_rectangle(1.0, 1.0, 2, 2);
  m.element_groups["broken"] = {99};
  BOOST_CHECK_THROW(geometry::write_msh(m, dir.file("broken.msh")), std::invalid_argument);
  BOOST_CHECK_THROW(geometry::write_msh(Mesh{}, dir.file("empty.msh")), std::invalid_argument);
  BOOST_CHECK_THROW(geometry::write_msh(geometry::make_structured_rectangle(1, 1, 1, 1),
                                        dir.file("no/such/dir/x.msh")),
                    std::runtime_error);
}

// Declared sizes beyond the file's length are refused before gmsh reserves memory for them
// (fuzz_msh finding: "0 1 0 199998694", a node block of 2e8 nodes in 900 bytes, made gmsh
// allocate 1.6 GB; fuzz/corpus/msh/regression_node_block_size.msh).
BOOST_AUTO_TEST_CASE(declared_sizes_fit_the_file) {
  geometry_test::TempDir dir("msh_sizes");
  const Mesh m = geometry::make_disc(1.0, 0.3);
  geometry::write_msh(m, dir.file("good.msh"));
  std::ifstream good_file(dir.file("good.msh"));
  std::stringstream good;
  good << good_file.rdbuf();
  BOOST_CHECK_NO_THROW(geometry::check_msh_sizes(good.str()));
  auto message = [](const std::string& text) {
    try {
      geometry::check_msh_sizes(text);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  BOOST_TEST(message(head + "$Nodes\n1 12 1 12\n0 1 0 199998694\n1\n0 0 0\n$EndNodes\n").find("declares 199998694 nodes in a file of") == 0);
  BOOST_TEST(message(head + "$Nodes\n1 99999999999 1 12\n").find("declares 99999999999 nodes") == 0);
  BOOST_TEST(message(head + "$Elements\n1 1 1 1\n2 1 2 88888888\n").find("declares 88888888 elements") == 0);
  BOOST_TEST(message(head + "$Entities\n0 0 77777777 0\n").find("declares 77777777 entities") == 0);
  BOOST_TEST(message(head + "$PhysicalNames\n66666666\n").find("declares 66666666 physical names") == 0);
  BOOST_TEST(message("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n55555555\n").find("declares 55555555 nodes") == 0);
  // binary 4.1 (counts size_t, ints 4 bytes): gmsh's own binary file passes; the fuzzer's (an
  // entity's count of physical tags 2^32 - 2, so that gmsh asked for 4 TB) does not
  auto file_text = [](const std::string& name) {
    std::ifstream f(std::string(INFLATE_SOURCE_DIR) + "/fuzz/corpus/msh/" + name, std::ios::binary);
    std::stringstream t;
    t << f.rdbuf();
    return t.str();
  };
  const std::string binary = file_text("sq_v41_binary.msh");
  BOOST_TEST(binary.size() > 1000);
  BOOST_CHECK_NO_THROW(geometry::check_msh_sizes(binary));
  BOOST_TEST(message(file_text("regression_binary_entity_size.msh")).find("declares ") == 0);
  // a section the scan cannot follow ("4-3" in an entity line) does not hide the next one's sizes
  BOOST_TEST(message(head + "$Entities\n0 1 0 0\n3 0 1 0 1 1 0 0 2  4-3 \n$EndEntities\n$Nodes\n9 12 1 12\n0 1 0 199998694\n")
                 .find("declares 199998694 nodes") == 0);
  BOOST_TEST(message(file_text("regression_unparsed_entity_then_nodes.msh")).find("declares 199998694 nodes") == 0);
  // node tags an element refers to lie within the nodes' tags (gmsh 4.8 looks them up unchecked:
  // SIGSEGV in GModel::getMeshVertexByTag for a binary element with node tag 2^64 - 1)
  const std::string nodes3 = "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n";
  BOOST_CHECK_NO_THROW(geometry::check_msh_sizes(head + nodes3 + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n"));
  BOOST_TEST(message(head + nodes3 + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 4000\n$EndElements\n") ==
             "element 1 refers to node tag 4000, which no node has");
  // 2.2: "0.64374+998402" is read as two numbers, as gmsh's fscanf does: the next node's tag is
  // then 0 and element 1's node 3 no node's (gmsh: SIGSEGV in _associateEntityWithMeshVertices)
  BOOST_TEST(message("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0.5+9 0\n3 0 1 0\n$EndNodes\n"
                     "$Elements\n1\n1 2 2 1 1 1 2 3\n$EndElements\n") == "element 1 refers to node tag 3, which no node has");
  BOOST_TEST(message(head + "$Nodes\n1 1 1 3\n2 1 0 1\n9\n0 0 0\n$EndNodes\n").find("declares node tag 9 outside") == 0);
  BOOST_TEST(message(file_text("regression_binary_element_node_tag.msh")).find("refers to node tag ") != std::string::npos);
  // read_msh names the file
  std::ofstream(dir.file("big.msh")) << head << "$Nodes\n1 12 1 12\n0 1 0 199998694\n";
  BOOST_CHECK_EXCEPTION(geometry::read_msh(dir.file("big.msh")), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("big.msh declares 199998694 nodes") != std::string::npos;
  });
}

BOOST_AUTO_TEST_SUITE_END()
